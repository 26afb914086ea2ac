"""The scripts in examples/python run headless and write their figures."""

import os
import subprocess
import sys

import pytest

from conftest import source


@pytest.mark.parametrize(
    "script, outputs",
    [
        ("fault_sets.py", ["paths.png"]),
        ("sweep_influence_range.py", ["influence_range.png", "influence_range.csv"]),
    ],
)
def test_example_runs(script, outputs, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, source(f"examples/python/{script}"), str(tmp_path)], env=env,
                       capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    for name in outputs:
        assert (tmp_path / name).stat().st_size > 100, name
