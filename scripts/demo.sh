#!/usr/bin/env bash
# The main job: the robot, its 16 fault sets, then the paper's map under all 11 controllable
# fault sets (the paper's five scenarios first) with per-run CSV and plots, a summary table and
# combined figures; then an S6 set, which must be refused.
set -uo pipefail
faultnav=${1:-build/cli/faultnav}
out=${2:-demo-out}
mkdir -p "$out"
"$faultnav" robot
echo
"$faultnav" faults
echo
"$faultnav" check maps/paper.yaml
echo
echo "== maps/paper.yaml under the 11 controllable fault sets (paper's scenarios: none, 1, 24, 23, 12)"
"$faultnav" sweep maps/paper.yaml --faults none,1,24,23,12,2,3,4,34,14,13 --out "$out/paper"
sweep_status=$?
echo
echo "== a fault injected mid-run: wheel 1 fails at 12.5 s"
"$faultnav" run maps/paper.yaml --fault-at 12.5:1 --out "$out/paper/fault_at_12.5_wheel_1"
echo
echo "== three failed wheels (S6) must be refused:"
if "$faultnav" run maps/paper.yaml --faults 123; then
  echo "demo: ERROR: an uncontrollable fault set was not refused" >&2
  exit 1
fi
echo
echo "== beyond the paper: the harder maps, the paper's reactive controller against route guidance"
maps=(maps/u_trap.yaml maps/maze.yaml maps/narrow_passage.yaml maps/goal_near_wall.yaml maps/forest.yaml maps/office.yaml maps/warehouse.yaml)
"$faultnav" verify "${maps[@]}" --planner fuzzy --faults none,1 --jobs 2 --junit "$out/harder_fuzzy.xml" | tail -1
"$faultnav" verify "${maps[@]}" --planner hybrid --faults all --jobs 2 --junit "$out/harder_hybrid.xml" | tail -1
"$faultnav" run maps/maze.yaml --planner hybrid --faults 24 --out "$out/maze_hybrid"
echo
echo "== real worlds: a Gazebo house and a COLLADA building read through the robot's height band"
"$faultnav" check maps/house.yaml
"$faultnav" export-map maps/house.yaml --resolution 0.05 --out "$out/house_map"
"$faultnav" run maps/house.yaml --planner hybrid --faults 24 --out "$out/house_hybrid"
echo "-- with the band's top above the lintels (2.0 m) the doors are closed:"
"$faultnav" verify maps/house.yaml --planner hybrid --faults none --max-obstacle-height 2.1 | tail -1
"$faultnav" verify maps/building.yaml --planner hybrid --faults all --jobs 2 | tail -1
echo
echo "demo: wrote $out/harder_{fuzzy,hybrid}.xml, $out/maze_hybrid, $out/house_map and $out/house_hybrid"
echo "demo: wrote $out/paper (summary.md, summary.csv, paths.png/svg, errors.png/svg, one folder per fault set)"
# The sweep exits 1 when some fault set did not reach the goal; the summary says which.
[[ $sweep_status -le 1 ]]
