"""Scenario: construction, keys, errors (the CLI's messages), dict/JSON round trips, pickling."""

import copy
import json
import pathlib
import pickle

import numpy as np
import pytest

import impedance_lab as il
from conftest import cli_error


def test_builtin_names_match_the_cli_list(cli):
    listing = cli("list").stdout
    for name, description in il.scenarios().items():
        assert name in listing
        assert description in listing
        assert il.Scenario(name).name == name


def test_every_parameter_key_of_the_cli_list_reads_and_has_its_default(cli):
    listing = cli("list").stdout
    sc = il.Scenario()  # the paper's values
    keys = sc.keys()
    assert keys == [p["key"] for p in il.parameters()]
    assert len(keys) == len(set(keys)) > 20
    for p in il.parameters():
        assert p["key"] in listing
        assert p["key"] in sc
        assert sc[p["key"]] == p["default"]
    assert "impedance.kts" not in sc


def test_paper_values_are_the_files(tmp_path):
    sc = il.Scenario("paper")
    # resources/scenarios/paper.json, independently of the module: the README's numbers.
    assert sc["impedance.mt"] == 2.0  # a per-axis key reads as one number when the axes agree
    assert sc["impedance.dt"] == 2.0
    assert sc["impedance.kt"] == 90.0
    assert sc["wall.ke"] == 2000.0
    assert sc["wall.x"] == 0.2
    assert sc["control.kp"] == 4000.0
    assert sc["sim.step"] == 1e-4
    assert sc["sim.plant"] == "analytic"
    assert sc["impedance.enabled"] is True


def test_repr_says_what_differs_from_the_builtin():
    sc = il.Scenario("paper")
    assert repr(sc) == "Scenario('paper')"
    sc.set("impedance.kt", 33)
    # It used to stay Scenario('paper'), as if nothing had changed.
    assert repr(sc) == "<Scenario 'paper, impedance.kt = 33.0'>"


def test_set_changes_one_key_and_reads_back():
    sc = il.Scenario("paper")
    sc.set("impedance.kt", 45)
    assert sc["impedance.kt"] == 45.0
    sc.set("impedance.dt", [20, 5])
    assert sc["impedance.dt"] == [20.0, 5.0]
    sc["wall.ke"] = np.float64(5000.5)
    assert sc["wall.ke"] == 5000.5
    sc.set("wall.enabled", np.bool_(False))
    assert sc["wall.enabled"] is False
    sc.set("wall.enabled", "on")  # the CLI's words
    assert sc["wall.enabled"] is True
    sc.set("sim.plant", "box2d")
    assert sc["sim.plant"] == "box2d"
    sc.set("trajectory.points", np.array([[0.1, 0.0], [0.2, -0.1]]))
    assert sc["trajectory.points"] == [[0.1, 0.0], [0.2, -0.1]]
    assert il.Scenario("paper")["impedance.kt"] == 90.0  # the built-in is untouched


@pytest.mark.parametrize("key,value,cli_value", [
    ("impedance.kt", -1, "-1"),
    ("impedance.kt", 1e9, "1e9"),
    ("impedance.mt", [1, 2, 3], "[1,2,3]"),
    ("wall.ke", "stiff", "stiff"),
    ("sim.plant", "mujoco", "mujoco"),
    ("wall.enabled", 3, "3"),
    ("wall.kee", 1, "1"),
    ("wall.ke", float("nan"), "nan"),  # the CLI's word nan is the number, as Python's float
    ("wall.be", float("-inf"), "-inf"),
])
def test_bad_values_raise_the_clis_message_and_change_nothing(cli, key, value, cli_value):
    sc = il.Scenario("paper")
    before = sc.to_json()
    with pytest.raises(ValueError) as raised:
        sc.set(key, value)
    assert isinstance(raised.value, il.ScenarioError)
    assert sc.to_json() == before
    done = cli("run", "--set", f"{key}={cli_value}", "--duration", "0.01", check=False)
    assert done.returncode == 2
    assert str(raised.value) == cli_error(done)
    assert raised.value.field == key


def test_unknown_key_read_raises_the_clis_message(cli):
    with pytest.raises(il.ScenarioError) as raised:
        il.Scenario()["wall.kee"]
    done = cli("run", "--set", "wall.kee=1", check=False)
    assert str(raised.value) == cli_error(done)
    assert "did you mean 'wall.ke'" in str(raised.value)


def test_unknown_scenario_and_missing_file_raise_the_clis_message(cli, tmp_path):
    for source in ["no-such-scenario", str(tmp_path / "absent.json")]:
        with pytest.raises(ValueError) as raised:
            il.Scenario(source)
        done = cli("run", "--scenario", source, check=False)
        assert done.returncode == 2
        assert str(raised.value) == cli_error(done)


def test_inconsistent_scenario_is_refused_at_validate_and_run(cli):
    sc = il.Scenario("paper")
    sc.set("sim.step", 1e-3)  # in range, but the sampled inner loop is unstable at the paper's gains
    with pytest.raises(il.ScenarioError) as raised:
        sc.validate()
    done = cli("run", "--set", "sim.step=1e-3", check=False)
    assert done.returncode == 2
    assert str(raised.value) == cli_error(done)
    with pytest.raises(il.ScenarioError):
        il.run(sc)


def test_from_a_file_a_path_and_a_dict(tmp_path, cli):
    text = json.dumps({"name": "soft", "impedance": {"kt": 30, "dt": [20, 5]}, "wall.ke": 5000})
    path = tmp_path / "soft.json"
    path.write_text(text)
    a = il.Scenario(str(path))
    b = il.Scenario(pathlib.Path(path))
    c = il.Scenario(json.loads(text))
    assert a == b == c
    assert a.name == "soft"
    assert a["impedance.dt"] == [20.0, 5.0]
    assert a["wall.ke"] == 5000.0
    assert a["wall.x"] == 0.2  # not given: the paper's


def test_bad_file_raises_the_clis_message(tmp_path, cli):
    path = tmp_path / "bad.json"
    path.write_text('{"impedance": {"kt": -5}}')
    with pytest.raises(ValueError) as raised:
        il.Scenario(str(path))
    assert str(raised.value) == cli_error(cli("run", "--scenario", path, check=False))
    path.write_text('{"impedance": ')
    with pytest.raises(ValueError) as raised:
        il.Scenario(str(path))
    assert str(raised.value) == cli_error(cli("run", "--scenario", path, check=False))


def test_bad_dict_raises():
    with pytest.raises(ValueError, match="unknown key 'impedance.ktt'"):
        il.Scenario({"impedance": {"ktt": 3}})
    with pytest.raises(TypeError):
        il.Scenario({"impedance": {"kt": object()}})
    with pytest.raises(TypeError):
        il.Scenario(42)


def test_to_dict_and_to_json_round_trip_and_the_cli_reads_them(tmp_path, cli):
    sc = il.Scenario("paper")
    sc.set("impedance.kt", 12.345678901234567)
    sc.set("wall.normal_deg", 170)
    sc.set("sim.duration", 0.01)
    d = sc.to_dict()
    assert list(d)[:1] == ["name"]
    assert d["impedance"]["kt"] == 12.345678901234567
    assert il.Scenario(d) == sc
    assert il.Scenario(json.loads(sc.to_json())) == sc
    path = tmp_path / "s.json"
    path.write_text(sc.to_json())
    cli("run", "--scenario", path, "--csv", tmp_path / "run.csv")
    record = json.loads((tmp_path / "run.json").read_text())
    assert il.Scenario(record) == sc  # the CLI's record holds the same scenario


def test_pickle_and_copy_keep_every_value():
    sc = il.Scenario("circle")
    sc.set("impedance.dt", [3.25, 7.5])
    sc.description = "a test"
    for other in [pickle.loads(pickle.dumps(sc)), copy.copy(sc), copy.deepcopy(sc), sc.copy(),
                  il.Scenario(sc)]:
        assert other == sc
        assert other.to_json() == sc.to_json()
        assert other.description == "a test"
    other = sc.copy()
    other.set("wall.ke", 1)
    assert other != sc
