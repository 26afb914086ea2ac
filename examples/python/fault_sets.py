#!/usr/bin/env python3
"""The paper's scenario from Python: the omniRob drives the paper map under each of the 11
controllable fault sets; the paths are plotted over the walls (paths.png) and tabulated.

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 fault_sets.py [OUT_DIR]
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt
from matplotlib.patches import Polygon

import faultnav


def draw_world(ax, world):
    for piece in world.obstacle_polygons():
        if len(piece) >= 3:
            ax.add_patch(Polygon(piece, closed=True, color="0.35"))
        else:
            ax.plot(piece[:, 0], piece[:, 1], color="0.35", linewidth=2)
    x_min, y_min, x_max, y_max = world.bounds
    ax.set_xlim(x_min, x_max)
    ax.set_ylim(y_min, y_max)
    ax.set_aspect("equal")


def main(out_dir: Path) -> int:
    out_dir.mkdir(parents=True, exist_ok=True)
    scene = faultnav.load_map(faultnav.find_data_file("maps/paper.yaml"))
    mission = scene.missions[0]
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_world(ax, scene.world)
    print("| faults | state | outcome | path [m] | min clearance [m] |")
    print("|---|---|---|---:|---:|")
    all_reached = True
    for faults in faultnav.CONTROLLABLE_FAULT_SETS:
        result = faultnav.run(scene, faults=faults)
        all_reached = all_reached and result.reached
        ax.plot(result.trajectory["x"], result.trajectory["y"], linewidth=1, label=f"{faults} ({result.state})")
        print(f"| {faults} | {result.state} | {result.outcome} | {result.path_length_m:.2f} | "
              f"{result.min_clearance_m:.3f} |")
    ax.plot(*mission["start"][:2], "go", label="start")
    ax.plot(*mission["goal"], "r*", markersize=12, label="goal")
    ax.set_title(f"{scene.name}: paths under the 11 controllable fault sets")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7, loc="upper left")
    fig.savefig(out_dir / "paths.png", dpi=120, bbox_inches="tight")
    print(f"wrote {out_dir / 'paths.png'}")
    return 0 if all_reached else 1


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "fault-sets-out")))
