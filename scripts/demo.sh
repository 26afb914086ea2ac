#!/usr/bin/env bash
# The main job: robot summary and the fault-set table (the controller issue adds the paper's
# scenarios and their plots).
set -euo pipefail
faultnav=${1:-build/cli/faultnav}
out=${2:-demo-out}
mkdir -p "$out"
"$faultnav" robot
echo
"$faultnav" faults
"$faultnav" faults --json > "$out/faults.json.tmp" && mv "$out/faults.json.tmp" "$out/faults.json"
echo
echo "demo: wrote $out/faults.json"
