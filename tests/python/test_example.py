"""The example app/python/examples/sweep_map.py runs headless and writes its figure."""

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "app/python/examples/sweep_map.py"


def test_sweep_map_writes_its_figure(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    out = tmp_path / "map.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(EXAMPLE), str(out), "--size", "6",
                           "--duration", "6"], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    import matplotlib.image
    height, width = matplotlib.image.imread(str(out)).shape[:2]
    assert width > 1000 and height > 400
    assert "best peak_force_n" in done.stdout
