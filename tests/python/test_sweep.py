"""sweep(): the CLI's `sweep` CSV, value for value (bit for bit after float()), and its errors."""

import math

import numpy as np
import pytest

import impedance_lab as il
from conftest import cli_error, read_csv

# Short runs keep the tests quick; the contact at 5 s is inside them.
DURATION = "5.6"


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def number(cell):
    return math.nan if cell == "" else float(cell)


def assert_equals_cli_sweep(result, path):
    header, columns = read_csv(path)
    assert list(result) == header
    n = len(columns["run"])
    for name in header:
        got = result[name]
        assert len(got) == n, name
        if name == "run":
            assert got.dtype == np.int64
            assert got.tolist() == [int(c) for c in columns[name]]
        elif name in ("status", "message") or getattr(got, "dtype", np.dtype("f8")).kind == "U":
            assert list(got) == columns[name], name
        else:
            expected = np.array([number(c) for c in columns[name]])
            same = (bits(got) == bits(expected)) | (np.isnan(got) & np.isnan(expected))
            assert same.all(), (name, np.flatnonzero(~same)[:5])


def cli_sweep(cli, tmp_path, *args):
    path = tmp_path / "sweep.csv"
    cli("sweep", "--duration", DURATION, *args, "--out", path, "-q")
    return path


def test_grid_equals_the_clis_csv(cli, tmp_path):
    path = cli_sweep(cli, tmp_path, "--grid", "impedance.kt=log:30:300:3",
                     "--grid", "wall.ke=[500,5000,50000]")
    sc = il.Scenario("paper")
    sc.set("sim.duration", float(DURATION))
    s = il.sweep(sc, {"impedance.kt": "log:30:300:3", "wall.ke": [500, 5000, 50000]})
    assert_equals_cli_sweep(s, path)
    # Row order: the last key varies fastest; both ends of a range are exact.
    assert s["run"].tolist() == list(range(9))
    assert s["wall.ke"].tolist() == [500, 5000, 50000] * 3
    assert s["impedance.kt"][0] == 30 and s["impedance.kt"][-1] == 300
    assert s["impedance.kt"][3] == pytest.approx(math.sqrt(30 * 300), rel=1e-12)
    assert (s["status"] == "ok").all()


def test_random_points_equal_the_clis(cli, tmp_path):
    path = cli_sweep(cli, tmp_path, "--grid", "impedance.dt=0:40:5", "--grid",
                     "wall.ke=log:100:100000:4", "--random", "6", "--seed", "7")
    sc = {"sim": {"duration": float(DURATION)}}
    s = il.sweep(sc, {"impedance.dt": "0:40:5", "wall.ke": "log:100:100000:4"}, random=6, seed=7)
    assert_equals_cli_sweep(s, path)
    assert ((s["wall.ke"] >= 100) & (s["wall.ke"] <= 1e5)).all()


def test_refused_and_diverged_points_are_rows_like_the_clis(cli, tmp_path):
    # sim.step = 1e-3 makes the paper's sampled inner loop unstable: refused, with the message;
    # Mt = 0.001 against Ke = 1e8 diverges (the run test's case), which needs a longer run.
    path = tmp_path / "bad.csv"
    cli("sweep", "--duration", "10", "--set", "wall.ke=1e8", "--grid", "impedance.mt=[0.001,2]",
        "--grid", "sim.step=[1e-4,1e-3]", "--out", path, "-q")
    sc = il.Scenario({"wall.ke": 1e8, "sim.duration": 10})
    s = il.sweep(sc, {"impedance.mt": [0.001, 2], "sim.step": [1e-4, 1e-3]})
    assert_equals_cli_sweep(s, path)
    assert s["status"].tolist() == ["diverged", "refused", "ok", "refused"]
    assert "sim.step" in s["message"][1]
    assert np.isnan(s["peak_force_n"][1])


def test_words_make_a_str_column(cli, tmp_path):
    path = cli_sweep(cli, tmp_path, "--grid", "sim.plant=[analytic,box2d]")
    sc = {"sim": {"duration": float(DURATION)}}
    s = il.sweep(sc, {"sim.plant": ["analytic", "box2d"]})
    assert s["sim.plant"].tolist() == ["analytic", "box2d"]
    assert_equals_cli_sweep(s, path)


def test_jobs_and_chunks_do_not_change_a_value():
    sc = {"sim": {"duration": 1.0}, "trajectory": {"t_end": 1.0}}
    grid = {"impedance.kt": "10:1000:5", "impedance.dt": [1, 10, 100]}
    whole = il.sweep(sc, grid, jobs=1)
    assert il.sweep_size(sc, grid) == 15
    for other in [il.sweep(sc, grid, jobs=2), il.sweep(sc, grid)]:
        for name in whole:
            assert np.array_equal(np.asarray(whole[name]), np.asarray(other[name]),
                                  equal_nan=np.asarray(whole[name]).dtype.kind == "f"), name
    parts = [il.sweep(sc, grid, begin=b, end=min(b + 4, 15)) for b in range(0, 15, 4)]
    for name in whole:
        joined = [x for p in parts for x in p[name]]
        if name in ("status", "message"):
            assert joined == list(whole[name]), name
        else:
            assert bits(joined).tolist() == bits(whole[name]).tolist(), name
    empty = il.sweep(sc, grid, begin=3, end=3)
    assert empty["run"].size == 0


@pytest.mark.parametrize("grid,cli_grid", [
    ({"impedance.ktt": "1:2:3"}, "impedance.ktt=1:2:3"),
    ({"impedance.kt": "10:100:0"}, "impedance.kt=10:100:0"),
    ({"wall.ke": "log:0:100:3"}, "wall.ke=log:0:100:3"),
    ({"impedance.kt": "100:10:3"}, "impedance.kt=100:10:3"),
    ({"impedance.kt": "10:1e9:3"}, "impedance.kt=10:1e9:3"),
    ({"wall.ke": [1, -5]}, "wall.ke=[1,-5]"),
])
def test_bad_specs_raise_the_clis_message(cli, tmp_path, grid, cli_grid):
    with pytest.raises(ValueError) as raised:
        il.sweep("paper", grid)
    with pytest.raises(ValueError) as raised_size:
        il.sweep_size("paper", grid)
    done = cli("sweep", "--grid", cli_grid, "--out", tmp_path / "x.csv", check=False)
    assert done.returncode == 2
    assert str(raised.value) == str(raised_size.value) == cli_error(done)
    assert not (tmp_path / "x.csv").exists()


def test_bad_arguments_raise():
    with pytest.raises(ValueError):
        il.sweep("paper", {})  # no axis
    with pytest.raises(ValueError):
        il.sweep("paper", {"wall.ke": "1:2:2"}, random=0)
    with pytest.raises(ValueError):
        il.sweep("paper", {"wall.ke": "1:2:2"}, random=3, seed=-1)
    # As the CLI's --seed without --random: a seed that would change nothing is refused.
    with pytest.raises(il.ScenarioError, match=r"seed is only for random=N"):
        il.sweep("paper", {"wall.ke": "1:2:2"}, seed=5)
    with pytest.raises(il.ScenarioError, match=r"seed is only for random=N"):
        il.sweep_size("paper", {"wall.ke": "1:2:2"}, seed=0)
    with pytest.raises(ValueError):
        il.sweep("paper", {"wall.ke": "1:2:2"}, jobs=0)
    with pytest.raises(il.ScenarioError, match=r"jobs = 1\.5 must be a whole number"):
        il.sweep("paper", {"wall.ke": "1:2:2"}, jobs=1.5)
    with pytest.raises(ValueError):
        il.sweep("paper", {"wall.ke": "1:2:2"}, begin=1, end=5)
    with pytest.raises(TypeError):
        il.sweep("paper", {"wall.ke": 5})


@pytest.mark.parametrize(
    "scenario, grid",
    [
        # 8 runs of 10 000 s: one chunk of batch lanes, minutes of work.
        ("paper", {"impedance.kt": "1:2:8"}),
        # 32 runs that differ only in the wall they never touch: one shared start of the whole run.
        ("paper-no-wall", {"wall.ke": "100:1000:32"}),
    ],
)
def test_ctrl_c_stops_a_sweep_of_long_runs_soon(scenario, grid):
    # Ctrl+C (SIGINT, sent by a timer) must raise KeyboardInterrupt within seconds, not when the
    # chunk or the shared start ends.
    import os
    import signal
    import threading
    import time

    sc = il.Scenario(scenario)
    sc.set("sim.duration", 10000)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            il.sweep(sc, grid, jobs=1)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10.0
