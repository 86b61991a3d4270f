"""run(): the CLI's CSV columns, value for value (bit for bit after float()), and divergence."""

import json
import math

import numpy as np
import pytest

import impedance_lab as il
from conftest import read_csv


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def assert_equals_cli_csv(result, path):
    header, columns = read_csv(path)
    assert [c["name"] for c in il.columns()] == header
    assert [k for k in result if isinstance(result[k], np.ndarray)] == header
    for name in header:
        expected = bits([float(cell) for cell in columns[name]])
        got = result[name]
        assert got.shape == expected.shape, name
        if got.dtype == np.bool_:
            got = got.astype(np.float64)
        mismatch = np.flatnonzero(bits(got) != expected)
        assert mismatch.size == 0, (name, mismatch[:5], got[mismatch[:5]])


def assert_metrics_equal_cli_record(result, path):
    record = json.loads(path.with_suffix(".json").read_text())["run"]
    assert record["status"] == result["status"]
    assert list(result["metrics"]) == [m["name"] for m in il.metrics()]
    assert list(result["metrics"]) == list(record["metrics"])
    for name, value in record["metrics"].items():
        got = result["metrics"][name]
        if value is None:
            assert math.isnan(got), name
        else:
            # The same type too: a count (contact_losses) is an int, as in the record.
            assert type(got) is type(value), (name, type(got), type(value))
            assert bits(got) == bits(float(value)), (name, got, value)


def test_paper_run_equals_the_clis_csv(cli, tmp_path):
    path = tmp_path / "paper.csv"
    cli("run", "--scenario", "paper", "--csv", path, "-q")
    r = il.run("paper")
    assert r["status"] == "ok" and r["message"] == ""
    assert_metrics_equal_cli_record(r, path)
    assert r["t"].size == 15001  # 0 to 15 s every 1 ms
    assert r["contact"].dtype == np.bool_
    assert_equals_cli_csv(r, path)
    # The README's figures, as a plausibility check of what was compared.
    assert abs(r["fx"]).max() == pytest.approx(17.1, abs=0.05)


def test_sample_and_overrides_equal_the_cli(cli, tmp_path):
    path = tmp_path / "soft.csv"
    cli("run", "--set", "impedance.kt=45", "--set", "impedance.dt=[20,5]", "--duration", "6.0037",
        "--sample", "0.005", "--plant", "box2d", "--csv", path, "-q")
    sc = il.Scenario("paper")
    sc.set("impedance.kt", 45)
    sc.set("impedance.dt", [20, 5])
    sc.set("sim.duration", 6.0037)
    sc.set("sim.plant", "box2d")
    r = il.run(sc, sample=0.005)
    assert_metrics_equal_cli_record(r, path)
    assert r["t"][0] == 0.0 and r["t"][-1] == pytest.approx(6.0037, abs=1e-4)  # the final row too
    assert_equals_cli_csv(r, path)


def test_bad_sample_raises_the_clis_message(cli):
    with pytest.raises(il.ScenarioError) as raised:
        il.run("paper", sample=0.00015)
    done = cli("run", "--sample", "0.00015", check=False)
    assert done.returncode == 2
    assert done.stderr.strip() == "impedance-lab-cli: " + str(raised.value)


def test_diverged_run_returns_what_ran(cli, tmp_path):
    # A feather-light target mass against a very stiff wall diverges after contact (at 9.6 s;
    # the CLI's divergence test): the CSV is kept up to the last finite row.
    path = tmp_path / "d.csv"
    done = cli("run", "--set", "impedance.mt=0.001", "--set", "wall.ke=1e8", "--duration", "10",
               "--csv", path, check=False)
    assert done.returncode == 3
    sc = il.Scenario({"impedance": {"mt": 0.001}, "wall": {"ke": 1e8}, "sim": {"duration": 10}})
    r = il.run(sc)
    assert r["status"] == "diverged"
    assert "diverged at t = " in r["message"]
    assert r["message"] in done.stderr
    assert 5000 < r["t"].size < 10001
    assert all(np.isfinite(r[c["name"]]).all() for c in il.columns())
    assert_equals_cli_csv(r, path)
    assert_metrics_equal_cli_record(r, path)


def test_run_accepts_names_dicts_and_scenarios_alike():
    a = il.run("paper-no-wall", sample=0.1)
    b = il.run(il.Scenario("paper-no-wall"), sample=0.1)
    c = il.run(il.Scenario("paper-no-wall").to_dict(), sample=0.1)
    for name in ("t", "x", "y", "fx", "q1"):
        assert bits(a[name]).tolist() == bits(b[name]).tolist() == bits(c[name]).tolist()
    assert not a["contact"].any()


def test_a_record_runs_at_the_sample_its_csv_was_written_with(cli, tmp_path):
    # As the CLI's `run` does without --sample: the record's sample_s, so the rows are its CSV's.
    path = tmp_path / "coarse.csv"
    cli("run", "--duration", "0.5", "--sample", "0.01", "--csv", path, "-q")
    for source in (path.with_suffix(".json"), str(path.with_suffix(".json")),
                   json.loads(path.with_suffix(".json").read_text())):
        r = il.run(source)
        assert r["t"].size == 51
        assert_equals_cli_csv(r, path)
    assert il.run(path.with_suffix(".json"), sample=0.1)["t"].size == 6  # a sample given wins
    assert il.run("paper-no-wall")["t"].size == 15001  # not a record: 0.001 s
    with pytest.raises(TypeError):
        il.run("paper", sample="0.01")
    assert il.run("paper-no-wall", sample=np.float32(0.5))["t"].size == 31  # NumPy numbers too


def test_an_experiments_events_are_replayed_as_by_the_cli(cli, tmp_path):
    # A Kt change in contact and a reset, in a scenario file and then in the CLI's record of it:
    # run() replays both, row for row and metric for metric as the CLI's `run`.
    exp = tmp_path / "exp.json"
    exp.write_text(json.dumps({"sim": {"duration": 7},
                               "events": [{"t": 6, "set": {"impedance.kt": 45}},
                                          {"t": 6.5, "reset": True}]}))
    path = tmp_path / "run.csv"
    cli("run", "--scenario", exp, "--csv", path, "-q")
    r = il.run(str(exp))
    assert_equals_cli_csv(r, path)
    assert_metrics_equal_cli_record(r, path)
    assert r["t"].size == 7002  # 0 to 6.5 s, the reset state, then 0.001 to 0.5 s: 6501 + 1 + 500
    again = il.run(path.with_suffix(".json"))  # the record, as a path
    assert_equals_cli_csv(again, path)
    with_dict = il.run(json.loads(exp.read_text()))
    assert_equals_cli_csv(with_dict, path)
    # A Scenario holds parameters only: a record with events is refused, not run without them.
    with pytest.raises(il.ScenarioError, match="replays 2 event"):
        il.Scenario(str(path.with_suffix(".json")))
