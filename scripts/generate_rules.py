#!/usr/bin/env python3
"""Writes planner/rules/run_to_goal.fis and planner/rules/obstacle_avoidance.fis.

The paper (Tables 1 and 2) prints sample rows and the shapes of the membership functions but
no numbers. The full tables below follow the samples (every sample row is reproduced; a test
checks that), and the parameters are our choice, documented here and in docs/design.md:

* Angles (angle to goal beta - theta, angle to obstacle) in rad, positive = left (CCW), nine
  terms forming a partition of unity: trapezoids at the ends, triangles peaking at
  -2.0, -1.0, -0.35, 0, 0.35, 1.0, 2.0 rad.
* Distance to goal in m: VeryClose < 1-3, Close ~3, Far ~8, VeryFar > 20 (range 0-60).
* Distance to obstacle in m: VeryClose < 0.3-0.8, Close ~0.8, Far ~1.6, VeryFar > 3 (range 0-10).
* Output: a normalised steering command in [-1, 1] (-1 = hardest right), nine constants
  -1, -0.75, -0.5, -0.3, 0, 0.3, 0.5, 0.75, 1 (the controller scales it to a yaw rate).

Run from the repository root; the outputs are committed.
"""
import itertools
import math
from pathlib import Path

ANGLE_TERMS = ["HighRight", "Right", "QuitRight", "CloseRight", "Forward", "CloseLeft", "QuitLeft", "Left", "HighLeft"]
PI = math.pi
ANGLE_MFS = [
    ("trapmf", [-PI, -PI, -2.6, -2.0]),
    ("trimf", [-2.6, -2.0, -1.0]),
    ("trimf", [-2.0, -1.0, -0.35]),
    ("trimf", [-1.0, -0.35, 0.0]),
    ("trimf", [-0.35, 0.0, 0.35]),
    ("trimf", [0.0, 0.35, 1.0]),
    ("trimf", [0.35, 1.0, 2.0]),
    ("trimf", [1.0, 2.0, 2.6]),
    ("trapmf", [2.0, 2.6, PI, PI]),
]
DIST_TERMS = ["VeryClose", "Close", "Far", "VeryFar"]
GOAL_DIST_MFS = [("trapmf", [0, 0, 1, 3]), ("trimf", [1, 3, 8]), ("trimf", [3, 8, 20]), ("trapmf", [8, 20, 60, 60])]
OBST_DIST_MFS = [("trapmf", [0, 0, 0.15, 0.4]), ("trimf", [0.15, 0.4, 0.9]), ("trimf", [0.4, 0.9, 1.8]), ("trapmf", [0.9, 1.8, 10, 10])]
OUT_TERMS = ["VeryLargeRight", "LargeRight", "Right", "SmallRight", "Forward", "SmallLeft", "Left", "LargeLeft", "VeryLargeLeft"]
OUT_VALUES = [-1.0, -0.75, -0.5, -0.3, 0.0, 0.3, 0.5, 0.75, 1.0]


def sign(v):
    return (v > 0) - (v < 0)


def run_to_goal(a, d):
    """a: angle term -4..4 (HighRight = -4), d: 0 VeryClose .. 3 VeryFar -> output -4..4.
    Steer toward the goal; harder the closer it is (Table 1)."""
    if a == 0:
        return 0
    m = abs(a)
    mag = [4, m, max(1, (3 * m) // 4), max(1, m // 2)][d]
    return sign(a) * mag


def obstacle_avoidance(g, d, b):
    """g: angle to goal -4..4, d: obstacle distance 0..3, b: angle to obstacle -4..4.
    Turn away from the obstacle's side; an obstacle dead ahead is passed on the goal's side
    (left when the goal is dead ahead too). Magnitude: VeryClose hardest; Close follows the
    goal angle (decisively for one dead ahead); far obstacles nudge (Table 2). An obstacle
    behind the robot while the goal is ahead only nudges."""
    direction = -sign(b) if b != 0 else (sign(g) if g != 0 else 1)
    if d >= 2 and abs(b) >= 3 and g != 0 and sign(g) == sign(b) and (g, d, b) != (3, 3, -3):
        mag = 0  # far, beside or behind, goal on the same side: let the attraction lead
    elif abs(b) == 4 and abs(g) <= 2:
        mag = 1
    elif b == 0 and d == 1:
        mag = max(3, abs(g))  # dead ahead and close: turn decisively (no sample constrains it)
    else:
        mag = [4, max(1, abs(g)), max(1, abs(g) // 2), 1][d]
    return direction * mag


TABLE1 = [("HighRight", "VeryClose", "VeryLargeRight"), ("Right", "VeryClose", "VeryLargeRight"),
          ("QuitRight", "VeryClose", "VeryLargeRight"), ("CloseRight", "VeryClose", "VeryLargeRight"),
          ("HighRight", "Close", "VeryLargeRight"), ("Right", "Close", "LargeRight"), ("QuitRight", "Close", "Right"),
          ("CloseRight", "Far", "SmallRight"), ("Forward", "Far", "Forward"), ("Forward", "VeryClose", "Forward"),
          ("Left", "VeryFar", "SmallLeft"), ("Left", "VeryClose", "VeryLargeLeft")]
# Table 2's "HighRight" output is VeryLargeRight.
TABLE2 = [("HighRight", "VeryClose", "HighRight", "VeryLargeLeft"), ("Right", "VeryClose", "Right", "VeryLargeLeft"),
          ("QuitRight", "VeryClose", "CloseRight", "VeryLargeLeft"), ("CloseRight", "VeryClose", "Forward", "VeryLargeRight"),
          ("HighRight", "Close", "HighRight", "VeryLargeLeft"), ("Right", "Close", "Left", "LargeRight"),
          ("QuitRight", "Close", "CloseLeft", "Right"), ("CloseRight", "Far", "Forward", "SmallRight"),
          ("Forward", "Far", "CloseRight", "SmallLeft"), ("Forward", "VeryClose", "Left", "VeryLargeRight"),
          ("Left", "VeryFar", "Right", "SmallLeft"), ("Left", "VeryClose", "Right", "VeryLargeLeft")]


def num(v):
    return repr(float(v)) if not float(v).is_integer() else str(int(v)) if abs(v) < 1e15 else repr(v)


def fmt_input(i, name, rng, terms, mfs):
    lines = [f"[Input{i}]", f"Name='{name}'", f"Range=[{num(rng[0])} {num(rng[1])}]", f"NumMFs={len(terms)}"]
    for k, (t, (kind, params)) in enumerate(zip(terms, mfs), 1):
        lines.append(f"MF{k}='{t}':'{kind}',[{' '.join(num(p) for p in params)}]")
    return "\n".join(lines)


def fmt_output(name):
    lines = ["[Output1]", f"Name='{name}'", "Range=[-1 1]", f"NumMFs={len(OUT_TERMS)}"]
    for k, (t, v) in enumerate(zip(OUT_TERMS, OUT_VALUES), 1):
        lines.append(f"MF{k}='{t}':'constant',[{num(v)}]")
    return "\n".join(lines)


def system(name, ninputs, nrules):
    return "\n".join(["[System]", f"Name='{name}'", "Type='sugeno'", "Version=2.0", f"NumInputs={ninputs}", "NumOutputs=1",
                      f"NumRules={nrules}", "AndMethod='prod'", "OrMethod='probor'", "ImpMethod='prod'", "AggMethod='sum'",
                      "DefuzzMethod='wtaver'"])


def write_system(path, name, rule, samples, inputs):
    """All rules of a complete table: one per combination of input terms, in MATLAB's order.
    Angle inputs are passed to `rule` as -4..4 (HighRight = -4), distances as 0..3. Asserts
    every sample row of the paper's table."""
    rules = []
    table = {}
    for combo in itertools.product(*(range(len(terms)) for _, _, terms, _ in inputs)):
        args = [i - 4 if terms is ANGLE_TERMS else i for i, (_, _, terms, _) in zip(combo, inputs)]
        o = rule(*args) + 4
        table[tuple(terms[i] for i, (_, _, terms, _) in zip(combo, inputs))] = OUT_TERMS[o]
        rules.append(" ".join(str(i + 1) for i in combo) + f", {o + 1} (1) : 1")
    for row in samples:
        assert table[row[:-1]] == row[-1], row
    sections = [system(name, len(inputs), len(rules))]
    sections += [fmt_input(k, n, rng, terms, mfs) for k, (n, rng, terms, mfs) in enumerate(inputs, 1)]
    sections += [fmt_output("SteeringCommand"), "[Rules]\n" + "\n".join(rules)]
    path.write_text("\n\n".join(sections) + "\n")


def main():
    out = Path("planner/rules")
    out.mkdir(parents=True, exist_ok=True)
    write_system(out / "run_to_goal.fis", "run_to_goal", run_to_goal, TABLE1,
                 [("AngleToGoal", (-PI, PI), ANGLE_TERMS, ANGLE_MFS),
                  ("DistanceToGoal", (0, 60), DIST_TERMS, GOAL_DIST_MFS)])
    write_system(out / "obstacle_avoidance.fis", "obstacle_avoidance", obstacle_avoidance, TABLE2,
                 [("AngleToGoal", (-PI, PI), ANGLE_TERMS, ANGLE_MFS),
                  ("DistanceToObstacle", (0, 10), DIST_TERMS, OBST_DIST_MFS),
                  ("AngleToObstacle", (-PI, PI), ANGLE_TERMS, ANGLE_MFS)])


if __name__ == "__main__":
    main()
