#!/usr/bin/env python3
"""Runs `faultnav verify --json` on a corpus scene and checks every case.

--expect reached: every case reaches its goal (verify passes).
--expect reached-or-reason: a case may fail where the robot cannot get through, but only with
its reason stated (a non-empty message) and never by a collision or a boundary violation.
Exit 77 (ctest: skipped) when the scene's world is absent; prints the cases either way.
"""
import argparse
import json
import os
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("faultnav")
parser.add_argument("scene")
parser.add_argument("--world", required=True, help="the world file the scene names (absent: skip)")
parser.add_argument("--expect", choices=["reached", "reached-or-reason"], required=True)
# Everything after "--" goes to `faultnav verify`.
argv = sys.argv[1:]
verify_args = argv[argv.index("--") + 1:] if "--" in argv else []
args = parser.parse_args(argv[:argv.index("--")] if "--" in argv else argv)

if not os.path.exists(args.world):
    print(f"skipped: no world corpus at {args.world}")
    sys.exit(77)

run = subprocess.run([args.faultnav, "verify", args.scene, "--json", "--quiet", *verify_args],
                     capture_output=True, text=True)
try:
    cases = json.loads(run.stdout)
except json.JSONDecodeError:
    print(f"verify exit {run.returncode}, no JSON:\n{run.stdout}\n{run.stderr}")
    sys.exit(1)

problems = []
for c in cases:
    label = f"{c['mission']} faults {c['faults_name']} ({c['robot']})"
    print(f"{label}: {c['outcome']}, path {c['path_length_m']:.2f} m, wall {c['wall_time_s']:.1f} s"
          + ("" if c["passed"] else f": {c['message']}"))
    if c["passed"]:
        continue
    if args.expect == "reached":
        problems.append(f"{label} did not pass: {c['outcome']}: {c['message']}")
    elif c["outcome"] in ("collision", "reached") or not c["message"].strip():
        problems.append(f"{label} failed as '{c['outcome']}' without a stated reason: '{c['message']}'")
if not cases:
    problems.append("verify ran no cases")
for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
