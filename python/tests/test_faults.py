"""FaultSet and fault_table against `faultnav faults --json`."""

import pytest

import faultnav


def test_fault_set_fields():
    f = faultnav.FaultSet("24")
    assert f.failed == [2, 4] and f.mask == 0b1010
    assert f.state == "S5" and f.controllable
    assert str(f) == "24" and f == "24" and f == faultnav.FaultSet([4, 2])
    assert faultnav.FaultSet("none").failed == [] and faultnav.FaultSet().state == "S1"
    assert not faultnav.FaultSet("123").controllable and faultnav.FaultSet("123").state == "S6"
    assert len({faultnav.FaultSet("12"), faultnav.FaultSet("21")}) == 1


def test_the_eleven_controllable_sets():
    assert [faultnav.FaultSet(s).controllable for s in faultnav.CONTROLLABLE_FAULT_SETS] == [True] * 11
    controllable = [row["name"] for row in faultnav.fault_table() if row["controllable"]]
    assert sorted(controllable) == sorted(faultnav.CONTROLLABLE_FAULT_SETS)


def test_fault_table_equals_the_cli(cli_json):
    assert faultnav.fault_table() == cli_json("faults")
    assert len(faultnav.fault_table()) == 16


def test_fault_table_for_another_robot(cli_json, tmp_path):
    from conftest import source

    robot = faultnav.load_robot()
    robot.half_track_m = 0.2
    table = faultnav.fault_table(robot)
    assert table[0]["state"] == "S1"
    path = source("robot/kuka_omnirob.yaml")
    assert faultnav.fault_table(path) == cli_json("faults", "--robot", path)


@pytest.mark.parametrize("text", ["5", "x", "1234567", "-1", "1.5"])
def test_bad_fault_sets_raise_faultnav_error(text):
    with pytest.raises(faultnav.Error):
        faultnav.FaultSet(text)


def test_robot_parameters_validate():
    robot = faultnav.load_robot()
    robot.validate()
    robot.mass_kg = float("nan")
    with pytest.raises(faultnav.Error, match="mass_kg"):
        robot.validate()
    with pytest.raises(faultnav.Error, match="mass_kg"):
        faultnav.fault_table(robot)
