"""faultnav.run against `faultnav run --json` and its trajectory.csv."""

import csv
import math

import numpy as np
import pytest

import faultnav
from conftest import source

PAPER = source("maps/paper.yaml")


def test_run_equals_the_cli(paper, cli, tmp_path):
    result = faultnav.run(paper, faults="24", seed=3)
    code, out, err = cli("run", PAPER, "--faults", "24", "--seed", "3", "--json", "--out", tmp_path)
    assert code == 0, err
    import json

    ref = json.loads(out)
    mine = result.to_dict()
    assert set(mine) == set(ref)
    for key in ref:
        if key != "wall_time_s":
            assert mine[key] == ref[key], key
    assert result.outcome == "reached" and result.reached
    assert result.faults == [2, 4] and result.state == "S5"
    # The trajectory holds trajectory.csv's columns, row for row.
    with open(tmp_path / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    t = result.trajectory
    assert len(rows) == len(t["time_s"]) == result.steps
    for column in rows[0]:
        if column in ("actual_faults", "known_faults"):
            assert list(t[column]) == [r[column] for r in rows]
            continue
        expected = np.array([float(r[column]) for r in rows])
        got = t[column].copy()
        if column == "obstacle_distance_m":
            got[~np.isfinite(got)] = -1.0
        assert got == pytest.approx(expected, abs=1e-3 if column == "time_s" else 1e-6), column
    assert t["x"] is t["x_m"] and t["theta"] is t["theta_rad"]


def test_fault_at_mid_run(paper):
    result = faultnav.run(paper, faults="none", fault_at=[(12.5, "1")])
    assert result.reached
    assert result.fault_schedule == [{"time_s": 12.5, "wheels": [1]}]
    detection = result.fdi["detections"][0]
    assert detection["wheel"] == 1 and detection["detected"]
    known = result.trajectory["known_faults"]
    times = result.trajectory["time_s"]
    assert (known[times < 12.5] == "none").all()
    assert known[-1] == "1"
    # The same schedule as strings, and as wheel numbers.
    again = faultnav.run(paper, faults="none", fault_at=["12.5:1"])
    assert again.to_dict()["path_length_m"] == result.path_length_m
    assert faultnav.run(paper, faults=[], fault_at=[(12.5, 1)]).path_length_m == result.path_length_m


def test_run_options_change_the_run(paper):
    base = faultnav.run(paper, faults="none")
    shorter = faultnav.run(paper, faults="none", max_time_s=5.0)
    assert shorter.outcome == "timeout" and not shorter.reached
    wider = faultnav.run(paper, faults="none", influence_range_m=3.0)
    assert wider.path_length_m != base.path_length_m
    known = faultnav.run(paper, faults="24", fdi=False)
    # No FDI: the controller knows the faults from the first period, nothing is "detected".
    assert not any(d["detected"] for d in known.fdi["detections"])
    assert known.trajectory["known_faults"][0] == "24"
    assert faultnav.run(paper, faults=faultnav.FaultSet("24")).path_length_m == faultnav.run(paper, "24").path_length_m


def test_scene_path_and_hybrid_planner():
    result = faultnav.run(PAPER, faults="13", planner="hybrid")
    assert result.reached and result.collisions == 0


def test_uncontrollable_set_is_an_outcome_not_an_exception(paper):
    result = faultnav.run(paper, faults="123")
    assert result.outcome == "uncontrollable" and not result.reached
    assert len(result.trajectory["time_s"]) == 0


def test_out_writes_the_cli_files(paper, tmp_path):
    faultnav.run(paper, faults="1", out=tmp_path / "run")
    for name in ("trajectory.csv", "result.json", "path.png", "path.svg", "torques.png", "error.png"):
        assert (tmp_path / "run" / name).stat().st_size > 0, name


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"faults": "5"}, "faults"),
        ({"faults": "12x"}, "faults"),
        ({"planner": "astar"}, "planner"),
        ({"fault_at": [(-1.0, "1")]}, "fault_at"),
        ({"fault_at": ["12.5"]}, "fault_at"),
        ({"fault_at": [(1.0,)]}, "fault_at"),
        ({"fault_at": [(1.0, "none")]}, "fault_at"),
        ({"mission": 3}, "mission"),
        ({"mission": -1}, "mission"),
        ({"seed": -2}, "seed"),
        ({"max_time_s": math.nan}, "max_time_s"),
        ({"max_time_s": -5}, "max_time_s"),
        ({"control_period_s": 0.0}, "control_period_s"),
        ({"influence_range_m": math.nan}, "influence_range_m"),
        ({"repulsion_gain": "strong"}, "repulsion_gain"),
        ({"rules": "/nonexistent/rules"}, "/nonexistent/rules"),
    ],
)
def test_bad_run_arguments_raise_faultnav_error(paper, kwargs, message):
    with pytest.raises(faultnav.Error, match=message):
        faultnav.run(paper, **kwargs)


def test_unknown_keyword_is_a_type_error(paper):
    with pytest.raises(TypeError):
        faultnav.run(paper, no_such_option=1)


def test_plant_robot_simulates_another_robot(paper, tmp_path):
    # The controller believes the omniRob; the simulated one is 50 % heavier, so it is slower.
    heavier = tmp_path / "heavier.yaml"
    text = open(source("robot/kuka_omnirob.yaml"), encoding="utf-8").read()
    heavier.write_text(text.replace("mass_kg: 150.0", "mass_kg: 225.0"), encoding="utf-8")
    base = faultnav.run(paper, faults="none")
    model_error = faultnav.run(paper, faults="none", plant_robot=heavier)
    assert model_error.reached and model_error.collisions == 0
    assert model_error.time_to_goal_s > base.time_to_goal_s
    cases = faultnav.verify(PAPER, faults="none", plant_robot=heavier)
    assert cases[0]["passed"]
    with pytest.raises(faultnav.Error, match="nothere.yaml"):
        faultnav.run(paper, faults="none", plant_robot=tmp_path / "nothere.yaml")


def test_integration_step_follows_the_robot():
    # The youBot's stable RK4 step (9.4 ms) is below 10 ms: with no step given it runs, split
    # into shorter sub-steps; a step it cannot take is refused with what to do.
    youbot = faultnav.load_map(PAPER, robot=source("robot/kuka_youbot_base_like.yaml"))
    result = faultnav.run(youbot, faults="24")
    assert result.reached and result.collisions == 0
    assert faultnav.run(youbot, faults="24", integration_step_s=0.005).reached
    with pytest.raises(faultnav.Error, match="integration step 0.02 s exceeds the stable RK4 step"):
        faultnav.run(youbot, faults="24", integration_step_s=0.02)
    cases = faultnav.verify(PAPER, faults="none", robot=source("robot/kuka_youbot_base_like.yaml"))
    assert cases[0]["passed"]
