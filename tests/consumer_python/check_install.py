"""Run by `make consumer` against `cmake --install` output, from outside the source tree: the
installed package imports, finds its installed data (not the source tree's) and works."""

import os
import sys
import tempfile

import numpy as np

import faultnav

prefix = os.path.realpath(sys.argv[1])
package = os.path.realpath(faultnav.__file__)
assert package.startswith(prefix), f"imported {package}, not the install under {prefix}"
data = os.path.realpath(faultnav.data_dir())
assert data == os.path.join(prefix, "share", "faultnav"), f"data_dir() is {data}"
scene = faultnav.load_map(faultnav.find_data_file("maps/paper.yaml"))
result = faultnav.run(scene, faults="24")
assert result.reached, result.message
q = scene.world.query(np.array([[10.0, 10.0, 0.0]]))
assert q["valid"][0]
engine = faultnav.fis.load(faultnav.find_data_file("planner/rules/run_to_goal.fis"))
assert engine.evaluate(np.zeros((1, 2))).shape == (1, 1)
with tempfile.TemporaryDirectory() as out:
    rows = faultnav.bench(faultnav.find_data_file("maps/paper.yaml"), planners="fuzzy", faults="24", runs=1, out=out)
    assert rows[0]["solved"] == 1
print(f"faultnav Python package at {os.path.dirname(package)}: data {data}, paper map 24: {result.outcome}")
