bounds: [0, 0, 10, 10]
start: [2, 2, 0]
goal: [8, 8]
obstacles:
  - box: {center: [5, 5], size: [1, 2], yaw: 0.3}
faults: "1"
fault_schedule: [{time_s: 1,s wheels: "2"}]
