#!/usr/bin/env python3
"""World.query from Python next to the C++ benchmark of the same query, in one run.

Times faultnav.World.query on 10^5 valid poses of the paper map (best of 5) and runs
bench_collision's BM_PaperMapNearest (the same map, the same pose distribution, one
CollisionWorld::nearest per iteration), then prints both per-pose figures side by side.
World.query does nearest() and is_valid() per pose, so it does a little more than the C++ loop.

    PYTHONPATH=build/python python3 bench/bench_python_query.py build/bench/bench_collision [OUT.json]
"""

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import faultnav

POSES = 100_000
REPEATS = 5


def cpp_per_query_us(bench_collision: str) -> float:
    out = subprocess.run([bench_collision, "--benchmark_filter=BM_PaperMapNearest$", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    run = json.loads(out)["benchmarks"][0]
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[run["time_unit"]]
    return run["real_time"] * scale


def python_query_s(world) -> float:
    rng = np.random.default_rng(7)
    candidates = rng.uniform(1.0, 44.0, size=(3 * POSES, 3))
    poses = candidates[world.query(candidates)["valid"]][:POSES]
    assert len(poses) == POSES
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        world.query(poses)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> int:
    bench_collision = sys.argv[1] if len(sys.argv) > 1 else "build/bench/bench_collision"
    scene = faultnav.load_map(faultnav.find_data_file("maps/paper.yaml"))
    print(f"timing World.query on {POSES} poses (best of {REPEATS}) and {bench_collision} ...", file=sys.stderr)
    total_s = python_query_s(scene.world)
    cpp_us = cpp_per_query_us(bench_collision)
    rows = {
        "poses": POSES,
        "python_total_ms": 1e3 * total_s,
        "python_per_pose_us": 1e6 * total_s / POSES,
        "cpp_per_query_us": cpp_us,
    }
    print("| | per pose [µs] | 10^5 poses [ms] |\n|---|---:|---:|")
    print(f"| Python World.query (nearest + is_valid) | {rows['python_per_pose_us']:.3f} | {rows['python_total_ms']:.1f} |")
    print(f"| C++ BM_PaperMapNearest (nearest) | {cpp_us:.3f} | {cpp_us * POSES / 1e3:.1f} |")
    if len(sys.argv) > 2:
        Path(sys.argv[2]).write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
