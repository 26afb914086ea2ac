# A U-shaped "bug trap" opening toward the start, with the goal behind it: the classic local
# minimum of potential-field controllers (Koren & Borenstein 1991). A free path exists around
# the U; the paper's reactive controller drives into it and gets stuck.
name: u_trap
robot: ../robot/kuka_omnirob.yaml
bounds: [0, 0, 45, 40]
start: [8, 20, 0]
goal: [36, 20]
goal_tolerance_m: 0.5
obstacles:
  - {name: back, box: {center: [22, 20], size: [0.4, 10.4], height: 2}}
  - {name: top_arm, box: {center: [18, 25], size: [8, 0.4], height: 2}}
  - {name: bottom_arm, box: {center: [18, 15], size: [8, 0.4], height: 2}}
