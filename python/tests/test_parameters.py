"""The parameter classes: attributes, keyword arguments and checks from the C++ tables, and runs
driven with them on the library's types."""

import json
import math

import pytest

import faultnav
from conftest import source

PAPER = source("maps/paper.yaml")

CLASSES = [
    faultnav.RunOptions,
    faultnav.FdiParameters,
    faultnav.ControllerParameters,
    faultnav.SafetyParameters,
    faultnav.HybridOptions,
    faultnav.RouteTracking,
    faultnav.RouteParameters,
]


def probes(entry):
    """Values at the ends of an entry's range and just beyond, with whether they belong."""
    low, high = entry["range"][1:-1].split(", ")
    values = [(math.nan, False)]
    whole = entry["kind"] in ("count", "periods", "flag")
    for text, open_end, away in ((low, entry["range"][0] == "(", -1.0), (high, entry["range"][-1] == ")", 1.0)):
        end = float(text)
        if math.isinf(end):
            values.append((away * 1e6, away > 0))
            continue
        inside = end - away * max(1e-12, 1e-12 * abs(end)) if open_end else end
        beyond = end + away if whole else (end if open_end else math.nextafter(end, away * math.inf))
        values += [(inside, True), (beyond, False)]
    return values


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_every_table_entry_is_an_attribute_checked_by_its_range(cls, cli):
    code, out, err = cli("params", "--json")
    assert code == 0, err
    listed = [e for e in json.loads(out) if e["structure"] == cls.__name__]
    entries = cls.parameters()
    assert [e["ompl_name"] for e in entries] == [e["ompl_name"] for e in listed]
    for entry in entries:
        for value, accepted in probes(entry):
            if entry["kind"] == "flag" and accepted:
                value = bool(value)
            p = cls()
            if accepted:
                setattr(p, entry["name"], value)
                assert getattr(p, entry["name"]) == value, entry["name"]
                assert cls(**{entry["name"]: value}).to_dict()[entry["name"]] == value
            else:
                with pytest.raises(faultnav.Error, match=f"{cls.__name__}: field '{entry['name']}'"):
                    setattr(p, entry["name"], value)


def test_keywords_and_nesting():
    opts = faultnav.RunOptions(stuck_time_s=12.0, use_fdi=False)
    assert opts.stuck_time_s == 12.0 and opts.use_fdi is False
    opts.controller.influence_range_m = 1.1  # nested structs are changed in place
    opts.safety.margin_m = 0.05
    assert opts.controller.influence_range_m == 1.1 and opts.safety.margin_m == 0.05
    copy = opts.copy()
    copy.controller.influence_range_m = 2.0
    assert opts.controller.influence_range_m == 1.1
    assert faultnav.RouteParameters(tree_samples=500).tree_samples == 500
    assert isinstance(faultnav.FdiParameters().debounce_samples, int)
    with pytest.raises(TypeError, match="no parameter 'influence_range'"):
        faultnav.ControllerParameters(influence_range=1.0)
    with pytest.raises(faultnav.Error, match="expected a number"):
        faultnav.ControllerParameters(influence_range_m="wide")
    # An explicit time limit is the limit.
    opts.time_limit_fits_mission = True
    opts.max_sim_time_s = 50.0
    assert opts.time_limit_fits_mission is False
    # Relations between fields are validate()'s.
    with pytest.raises(faultnav.Error, match="integration_step_s"):
        faultnav.RunOptions(integration_step_s=0.05).validate()


def test_defaults_follow_the_robot():
    agv = faultnav.load_robot(source("robot/heavy_agv.yaml"))
    scaled = faultnav.default_run_options(agv)
    assert scaled.controller.influence_range_m > faultnav.ControllerParameters().influence_range_m
    assert scaled.fdi.residual_threshold_Nm == pytest.approx(0.15 * agv.max_wheel_torque_Nm)
    hybrid = faultnav.hybrid_options_for(agv)
    assert hybrid.tracking.look_ahead_m > faultnav.RouteTracking().look_ahead_m
    assert hybrid.tracking.arrival_tolerance_m == faultnav.RouteTracking().arrival_tolerance_m  # as tuned


def test_run_with_options_is_the_cli_run_with_params(paper, cli):
    opts = faultnav.RunOptions.for_scene(paper)
    opts.exact_obstacle_distance = True
    opts.controller.influence_range_m = 1.2
    opts.safety.margin_m = 0.05
    result = faultnav.run(paper, faults="24", options=opts)
    code, out, err = cli("run", PAPER, "--faults", "24", "--param", "influence_range=1.2", "--param",
                         "safety_margin=0.05", "--json")
    assert code == 0, err
    ref = json.loads(out)
    assert result.path_length_m == ref["path_length_m"] and result.steps == ref["steps"]
    assert result.path_length_m != faultnav.run(paper, faults="24").path_length_m


def test_hybrid_options_reach_the_route_search(paper):
    hybrid = faultnav.HybridOptions.for_scene(paper)
    base = faultnav.run(paper, faults="24", planner="hybrid", hybrid_options=hybrid)
    assert base.reached
    hybrid.track_route = False  # the via-point scheme: another drive
    via = faultnav.run(paper, faults="24", planner="hybrid", hybrid_options=hybrid)
    assert via.path_length_m != base.path_length_m
