"""Sweeps across a Dask cluster: the same result as impedance_lab.sweep(), from many machines.

    >>> from distributed import Client
    >>> import impedance_lab as il, impedance_lab.dask
    >>> client = Client("tcp://scheduler:8786")      # `dask scheduler`, `dask worker` on the machines
    >>> s = impedance_lab.dask.sweep(client, "paper",
    ...                              {"impedance.kt": "log:10:1000:50", "wall.ke": "log:100:1e5:50"})

The sweep is split into chunks of consecutive run indices, each one task (il.sweep with begin and
end on a worker, one thread), big enough that Dask's per-task overhead (a few milliseconds to a
few tens on a busy machine, measured) is lost in at least a second of simulation. Scenarios
travel as plain dicts, results as dicts of NumPy arrays; the result is put back in run order and
equals the local sweep's value for value. Every worker needs impedance_lab importable (installed,
or on its PYTHONPATH).
"""

import math
import time

try:
    import distributed  # noqa: F401  (Dask's scheduler, client and workers)
except ImportError as error:  # pragma: no cover - depends on the machine
    raise ImportError(
        "impedance_lab.dask needs Dask's distributed scheduler, which is not installed: "
        "on Debian, install the package python3-distributed (apt-get install python3-distributed)"
    ) from error

import numpy as np

from . import _impedance_lab as _il

__all__ = ["sweep", "chunk_bounds"]

# Seconds of simulation per task: at least MIN_TASK_SECONDS (the measured overhead per task is
# under 1% of it), growing to MAX_TASK_SECONDS on big sweeps while every worker thread still gets
# about TASKS_PER_THREAD tasks to balance the load.
MIN_TASK_SECONDS = 1.0
MAX_TASK_SECONDS = 10.0
TASKS_PER_THREAD = 4
# The local estimate of a run's cost: runs from the start of the sweep, doubling in number until
# they took this long (their rows are kept: the first part of the result).
ESTIMATE_SECONDS = 0.2


def _run_chunk(scenario, grid, random, seed, begin, end):
    """One task: the sweep's runs [begin, end) on this worker, one thread (Dask's threads are
    the parallelism), as a dict of NumPy arrays."""
    return _il.sweep(scenario, grid, random, seed, jobs=1, begin=begin, end=end)


def _plain_grid(grid):
    """The grid with lists of Python numbers and words (no NumPy types), so it pickles small."""
    out = {}
    for key, spec in grid.items():
        out[str(key)] = spec if isinstance(spec, str) else np.asarray(spec).tolist()
    return out


def _concatenate(parts):
    """The parts' columns joined in order; a dict with the same keys as each part."""
    out = {}
    for key, first in parts[0].items():
        if isinstance(first, np.ndarray):
            out[key] = np.concatenate([p[key] for p in parts])
        else:
            out[key] = [item for p in parts for item in p[key]]
    return out


def _threads(client):
    workers = client.scheduler_info().get("workers", {})
    return max(1, sum(w.get("nthreads", 1) for w in workers.values()))


def chunk_bounds(begin, end, chunk_runs):
    """The [begin, end) ranges of consecutive run indices, chunk_runs each (the last shorter)."""
    return [(b, min(b + chunk_runs, end)) for b in range(begin, end, chunk_runs)]


def sweep(client, sc, grid, random=None, seed=None, chunk_runs=None, retries=3):
    """Runs impedance_lab.sweep(sc, grid, random, seed) on a Dask cluster; returns the same dict.

    client      a distributed.Client (Client("tcp://scheduler:8786"), or a LocalCluster's)
    sc, grid, random, seed
                as impedance_lab.sweep(): the base scenario (Scenario, built-in name, file path or
                dict) and {key: spec} in the CLI's --grid forms, the last key varying fastest
    chunk_runs  runs per task; None: from a local estimate of a run's cost, so that a task holds
                MIN_TASK_SECONDS to MAX_TASK_SECONDS of work (the runs of that estimate, the first
                of the sweep, are kept as the result's first rows instead of being sent)
    retries     how often Dask re-runs a task that raised (a task lost with its worker is
                rescheduled by Dask itself)

    Returns the dict of impedance_lab.sweep(): "run", each key, "status", each metric,
    "message", in run order, equal to the local sweep's value for value. A bad spec raises
    ScenarioError (a ValueError) before any task is sent; so does a chunk_runs below 1.
    """
    scenario = _il.Scenario(sc)
    total = _il.sweep_size(scenario, grid, random, seed)  # a bad spec raises here, nothing sent
    if chunk_runs is not None and not (isinstance(chunk_runs, (int, float))
                                       and math.isfinite(chunk_runs)
                                       and int(chunk_runs) == chunk_runs and chunk_runs >= 1):
        raise _il.ScenarioError(f"chunk_runs = {chunk_runs!r} must be a whole number >= 1")
    plain = _plain_grid(grid)
    base = scenario.to_dict()

    parts = []
    start = 0
    if chunk_runs is None:
        # Time the first runs here; their rows are the result's first rows.
        count, elapsed = 1, 0.0
        while start < total:
            end = min(start + count, total)
            t0 = time.perf_counter()
            parts.append(_il.sweep(base, plain, random, seed, jobs=1, begin=start, end=end))
            elapsed += time.perf_counter() - t0
            start = end
            if elapsed >= ESTIMATE_SECONDS:
                break
            count *= 2
        per_run = elapsed / max(start, 1)
        remaining = total - start
        task_seconds = min(MAX_TASK_SECONDS, max(
            MIN_TASK_SECONDS, per_run * remaining / (TASKS_PER_THREAD * _threads(client))))
        chunk_runs = max(1, math.ceil(task_seconds / max(per_run, 1e-9)))

    bounds = chunk_bounds(start, total, int(chunk_runs))
    if bounds:
        n = len(bounds)
        futures = client.map(_run_chunk, [base] * n, [plain] * n, [random] * n, [seed] * n,
                             [b for b, _ in bounds], [e for _, e in bounds],
                             pure=False, retries=retries)
        parts.extend(client.gather(futures))
    return _concatenate(parts)
