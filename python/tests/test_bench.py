"""faultnav.bench: the CLI's benchmark, its summary rows returned."""

import json

import pytest

import faultnav
from conftest import source

PAPER = source("maps/paper.yaml")


def test_bench_returns_the_summary_it_writes(tmp_path, cli):
    rows = faultnav.bench(PAPER, planners=["fuzzy", "RRTConnect"], faults=["24"], runs=2, time_s=1.0,
                          out=tmp_path / "py")
    assert rows == json.loads((tmp_path / "py" / "summary.json").read_text())
    assert [(r["planner"], r["faults"], r["runs"]) for r in rows] == [("fuzzy", "24", 2), ("RRTConnect", "24", 2)]
    fuzzy = rows[0]
    assert fuzzy["solved"] == 2 and fuzzy["collisions"] == 0 and fuzzy["state"] == "S5"
    for name in ("summary.md", "summary.csv", "summary.png", "summary.svg"):
        assert (tmp_path / "py" / name).stat().st_size > 0
    # The CLI with the same arguments gives the same experiments and the same fuzzy results (the
    # fuzzy planner is deterministic; OMPL's sampling planners run against the clock).
    code, _, err = cli("bench", PAPER, "--planners", "fuzzy,RRTConnect", "--faults", "24", "--runs", "2", "--time",
                       "1", "--out", tmp_path / "cli", "--quiet")
    assert code == 0, err
    ref = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert [(r["experiment"], r["planner"], r["runs"]) for r in ref] == [
        (r["experiment"], r["planner"], r["runs"]) for r in rows
    ]
    for key in ("solved", "median_path_length_m", "median_min_clearance_m", "collisions"):
        assert ref[0][key] == fuzzy[key], key


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"planners": "fuzzy,NoSuchPlanner"}, "--planners"),
        ({"faults": "123"}, "not controllable"),
        ({"runs": 0}, "runs"),
        ({"time_s": -1}, "--time"),
        ({"shard": "3/2"}, "--shard"),
        ({"jobs": 0}, "jobs"),
    ],
)
def test_bad_bench_arguments_raise_faultnav_error(tmp_path, kwargs, message):
    with pytest.raises(faultnav.Error, match=message):
        faultnav.bench(PAPER, out=tmp_path, **kwargs)
