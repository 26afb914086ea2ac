"""faultnav.verify against `faultnav verify --json`."""

import pytest

import faultnav
from conftest import source

PAPER = source("maps/paper.yaml")
U_TRAP = source("maps/u_trap.yaml")


def without_times(cases):
    return [{k: v for k, v in c.items() if k != "wall_time_s"} for c in cases]


def test_verify_equals_the_cli(cli_json):
    cases = faultnav.verify([PAPER, U_TRAP], faults="none,24", planner="fuzzy")
    ref = cli_json("verify", PAPER, U_TRAP, "--faults", "none,24", "--quiet")
    assert without_times(cases) == without_times(ref)
    assert len(cases) == 4
    for c in cases:
        assert {"map", "mission", "faults", "state", "outcome", "passed", "message"} <= set(c)


def test_verify_cases_pass_and_fail_honestly():
    cases = faultnav.verify(PAPER, faults=["24", "123"])
    assert cases[0]["passed"] and cases[0]["outcome"] == "reached" and cases[0]["state"] == "S5"
    assert not cases[1]["passed"] and cases[1]["outcome"] == "uncontrollable" and cases[1]["state"] == "S6"


def test_verify_hybrid_and_junit(tmp_path):
    junit = tmp_path / "verify.xml"
    cases = faultnav.verify(PAPER, faults="1", planner="hybrid", junit=junit)
    assert cases[0]["passed"], cases[0]["message"]
    text = junit.read_text()
    assert 'tests="1"' in text and 'failures="0"' in text


def test_verify_map_options_apply_to_every_map():
    cases = faultnav.verify(source("meshes/paper_wall_1.stl"), faults="none", start=(10, 10, 0.78), goal=(35, 35),
                            bounds=(0, 0, 45, 45))
    assert cases[0]["passed"], cases[0]["message"]


@pytest.mark.parametrize(
    "args, kwargs, message",
    [
        (("/nonexistent.yaml",), {}, "/nonexistent.yaml"),
        ((PAPER,), {"faults": "9"}, "faults"),
        ((PAPER,), {"faults": []}, "faults: names no fault set"),
        ((PAPER,), {"planner": "rrt"}, "planner"),
        ((PAPER,), {"jobs": 0}, "jobs"),
        ((PAPER,), {"max_time_s": 0}, "max_time_s"),
        ((PAPER,), {"robot": "/nonexistent/robot.yaml"}, "robot.yaml"),
        ((source("meshes/paper_wall_1.stl"),), {}, "no start/goal mission"),
    ],
)
def test_bad_verify_input_raises_faultnav_error(args, kwargs, message):
    with pytest.raises(faultnav.Error, match=message.replace(".", r"\.")):
        faultnav.verify(*args, **kwargs)
