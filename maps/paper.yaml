# The paper's Figure 2 (Alshorman et al., "Fuzzy-Based Fault-Tolerant Control for
# Omnidirectional Mobile Robot"): a bounded workspace with four walls, start (10, 10) m,
# goal (35, 35) m. The paper prints no wall coordinates; ours put wall 1 across the straight
# line from start to goal (the paper's robot "could not reach the final destination with a
# straight line") and the others beside the route. Wall meshes: scripts/generate_meshes.py.
name: paper
description: Paper Figure 2 - four walls, start (10, 10), goal (35, 35)
robot: ../robot/kuka_omnirob.yaml
bounds: [0, 0, 45, 45]
start: [10, 10, 0.7853981633974483]   # facing the goal, as the paper's robot starts
goal: [35, 35]
goal_tolerance_m: 0.5
obstacles:
  - {name: wall_1, mesh: ../meshes/paper_wall_1.stl}
  - {name: wall_2, mesh: ../meshes/paper_wall_2.stl}
  - {name: wall_3, mesh: ../meshes/paper_wall_3.stl}
  - {name: wall_4, mesh: ../meshes/paper_wall_4.stl}
