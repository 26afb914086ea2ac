#!/usr/bin/env python3
"""Sweeps d_o, the obstacle controller's range, on the paper map: the share of the 11
controllable fault sets that reach the goal and their mean path length, per d_o
(influence_range.png, influence_range.csv).

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 sweep_influence_range.py [OUT_DIR]
"""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt
import numpy as np

import faultnav

RANGES_M = [1.0, 1.5, 2.0, 2.5, 3.0, 4.0]


def sweep(scene):
    rows = []
    for d_o in RANGES_M:
        results = [faultnav.run(scene, faults=f, influence_range_m=d_o) for f in faultnav.CONTROLLABLE_FAULT_SETS]
        reached = [r for r in results if r.reached]
        rows.append({
            "influence_range_m": d_o,
            "success_rate": len(reached) / len(results),
            "mean_path_length_m": float(np.mean([r.path_length_m for r in reached])) if reached else float("nan"),
            "collisions": sum(r.collisions for r in results),
        })
        print(f"d_o = {d_o:.1f} m: {len(reached)}/{len(results)} reached", flush=True)
    return rows


def main(out_dir: Path) -> int:
    out_dir.mkdir(parents=True, exist_ok=True)
    scene = faultnav.load_map(faultnav.find_data_file("maps/paper.yaml"))
    rows = sweep(scene)
    with open(out_dir / "influence_range.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    d_o = [r["influence_range_m"] for r in rows]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    top.plot(d_o, [100 * r["success_rate"] for r in rows], "o-")
    top.set_ylabel("reached [% of fault sets]")
    top.set_ylim(0, 105)
    bottom.plot(d_o, [r["mean_path_length_m"] for r in rows], "s-", color="tab:orange")
    bottom.set_ylabel("mean path, reached [m]")
    bottom.set_xlabel("d_o, influence range [m]")
    top.set_title(f"{scene.name}: obstacle range d_o over the 11 controllable fault sets")
    fig.savefig(out_dir / "influence_range.png", dpi=120, bbox_inches="tight")
    print(f"wrote {out_dir / 'influence_range.png'} and influence_range.csv")
    return 0 if all(r["collisions"] == 0 for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "influence-range-out")))
