"""Impedance Lab from Python (the compiled module's documentation follows)."""

from . import _impedance_lab
from ._impedance_lab import *  # noqa: F401,F403  (the public API is the extension's)
from ._impedance_lab import __version__  # noqa: F401

__doc__ = _impedance_lab.__doc__
Scenario.__module__ = __name__  # noqa: F405  (impedance_lab.Scenario in help, repr and pickles)
ScenarioError.__module__ = __name__  # noqa: F405
__all__ = [name for name in dir(_impedance_lab) if not name.startswith("_")]
