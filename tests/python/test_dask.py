"""impedance_lab.dask: a sweep over a local Dask cluster equals the local sweep exactly, also when
a worker dies in the middle; a bad spec sends nothing; the module says what to install."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import impedance_lab as il

distributed = pytest.importorskip("distributed")
import impedance_lab.dask as ild  # noqa: E402

# 24 short runs: 0.8 s each of simulated time, a few tens of milliseconds of work.
SCENARIO = {"sim": {"duration": 0.8}, "trajectory": {"t_end": 0.8}}
GRID = {"impedance.kt": "log:10:1000:6", "wall.ke": [500, 5000, 50000, 5e5]}


@pytest.fixture(scope="module")
def client():
    # Loopback only, no dashboard; two worker processes of one thread each, with nannies that
    # restart a worker that dies.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def assert_same(a, b):
    assert list(a) == list(b)
    for name in a:
        x, y = a[name], b[name]
        if isinstance(x, np.ndarray) and x.dtype.kind == "f":
            assert x.dtype == y.dtype and x.shape == y.shape, name
            assert (x.view(np.uint64) == y.view(np.uint64)).all(), name  # NaN too, bit for bit
        else:
            assert list(x) == list(y), name


@pytest.fixture(scope="module")
def local():
    return il.sweep(SCENARIO, GRID)


def test_distributed_equals_local(client, local):
    s = ild.sweep(client, SCENARIO, GRID, chunk_runs=5)  # 5 tasks, the last shorter
    assert_same(s, local)
    assert s["run"].tolist() == list(range(24))


def test_default_chunks_and_random_points_equal_local(client):
    sc = il.Scenario(SCENARIO)
    assert_same(ild.sweep(client, sc, GRID), il.sweep(sc, GRID))
    assert_same(ild.sweep(client, sc, GRID, random=9, seed=4, chunk_runs=2),
                il.sweep(sc, GRID, random=9, seed=4))


def test_chunk_bounds_cover_every_run_once():
    assert ild.chunk_bounds(0, 10, 4) == [(0, 4), (4, 8), (8, 10)]
    assert ild.chunk_bounds(3, 3, 4) == []


def test_a_worker_killed_mid_sweep_still_gives_the_whole_result(client):
    # 16 runs of the paper's 15 s in 8 tasks: each task long enough to be caught running.
    sc = "paper"
    grid = {"impedance.kt": "log:10:1000:8", "wall.ke": [500, 50000]}
    expected = il.sweep(sc, grid)
    before = set(client.scheduler_info()["workers"])
    outcome = {}

    def run():
        try:
            outcome["result"] = ild.sweep(client, sc, grid, chunk_runs=2, retries=3)
        except BaseException as error:  # reported below
            outcome["error"] = error

    sweeper = threading.Thread(target=run)
    sweeper.start()

    def chunk_states():
        return client.run_on_scheduler(lambda dask_scheduler: [
            ts.state for key, ts in dask_scheduler.tasks.items() if "_run_chunk" in str(key)])

    # After the first chunk is done, and while others run, end one busy worker's process.
    deadline = time.monotonic() + 120
    while "memory" not in chunk_states():
        assert time.monotonic() < deadline and sweeper.is_alive(), outcome
        time.sleep(0.02)
    busy = [w for w, tasks in client.processing().items() if tasks]
    assert busy, "no worker was running a chunk"
    states = chunk_states()
    assert states.count("memory") < len(states), "the sweep ended before the kill"
    try:
        client.run(os._exit, 1, workers=[busy[0]])
    except Exception:  # the worker's connection closes as it dies
        pass
    sweeper.join(timeout=180)
    assert not sweeper.is_alive()
    assert "error" not in outcome, outcome.get("error")
    assert_same(outcome["result"], expected)
    client.wait_for_workers(2, timeout=60)
    after = set(client.scheduler_info()["workers"])
    assert busy[0] not in after and len(after - before) == 1  # the nanny started a new one


def test_bad_spec_raises_before_any_task_is_sent(client, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a task was sent")

    monkeypatch.setattr(client, "map", refuse)
    monkeypatch.setattr(client, "submit", refuse)
    def keys():
        return set(client.run_on_scheduler(
            lambda dask_scheduler: [str(k) for k in dask_scheduler.tasks]))

    known = keys()
    for grid in [{"impedance.ktt": "1:2:3"}, {"impedance.kt": "10:100:0"},
                 {"wall.ke": "log:0:100:3"}, {"impedance.kt": "100:10:3"}]:
        with pytest.raises(ValueError) as raised:
            ild.sweep(client, SCENARIO, grid)
        with pytest.raises(ValueError) as local_raised:
            il.sweep(SCENARIO, grid)
        assert str(raised.value) == str(local_raised.value)
    with pytest.raises(ValueError):
        ild.sweep(client, SCENARIO, GRID, chunk_runs=0)
    for bad in [float("nan"), float("inf"), 2.5, "3"]:
        with pytest.raises(il.ScenarioError, match="chunk_runs = .* must be a whole number"):
            ild.sweep(client, SCENARIO, GRID, chunk_runs=bad)
    with pytest.raises(ValueError):
        ild.sweep(client, {"impedance": {"kt": -1}}, GRID)
    assert keys() <= known  # nothing new reached the scheduler


def test_without_distributed_the_module_imports_and_dask_names_the_package():
    code = ("import sys; sys.modules['distributed'] = None\n"
            "import impedance_lab\n"
            "assert impedance_lab.run('paper', sample=1.0)['status'] == 'ok'\n"
            "try:\n"
            "    import impedance_lab.dask\n"
            "except ImportError as e:\n"
            "    print(e)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert "python3-distributed" in done.stdout
