"""faultnav.fis against `faultnav fis eval`."""

import numpy as np
import pytest

import faultnav
from conftest import source

RULES = ["planner/rules/run_to_goal.fis", "planner/rules/obstacle_avoidance.fis", "tests/data/all_terms.fis"]


@pytest.mark.parametrize("relative", RULES)
def test_evaluate_equals_fis_eval(relative, cli):
    engine = faultnav.fis.load(source(relative))
    k = len(engine.inputs)
    rng = np.random.default_rng(11)
    inputs = rng.uniform(-4, 4, size=(200, k))
    stdin = "\n".join(" ".join(repr(float(v)) for v in row) for row in inputs) + "\n"
    code, out, err = cli("fis", "eval", source(relative), stdin=stdin)
    assert code == 0, err
    ref = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    got = engine.evaluate(inputs)
    assert got.shape == (200, len(engine.outputs))
    np.testing.assert_allclose(got, ref, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(engine.evaluate(inputs[3]), got[3])


def test_engine_description():
    engine = faultnav.fis.load(source("planner/rules/run_to_goal.fis"))
    assert engine.name == "run_to_goal" and len(engine.inputs) == 2 and engine.rule_count == 36
    assert "[System]" in engine.to_fis()


def test_bad_input(tmp_path):
    engine = faultnav.fis.load(source("planner/rules/run_to_goal.fis"))
    with pytest.raises(faultnav.Error, match=r"\(N, 2\)"):
        engine.evaluate(np.zeros((3, 3)))
    with pytest.raises(faultnav.Error, match="missing.fis"):
        faultnav.fis.load(tmp_path / "missing.fis")
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\nType='mamdani'\n")
    with pytest.raises(faultnav.Error, match="bad.fis"):
        faultnav.fis.load(bad)
