# A U- Upotentml
bounds: [0, 0, 45, 40]
start: [8, 20, 0]
goal: [36, 20]#ÿÿ  yaw: 0.È}
faults: "1"
fault_schedule: [ck UpotentmlresolutA U-shand g0]
start: [otentmlresolutA U-shand g0]
start: [8, 20, 0]
goal: etsshand gets stuck Upotÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ [36, 20]# A U-shand g0]
start: [8, 20, 0]
goal: etsshand gets stuck UpotentmlresolutA U-shand g0]
start: [8, 20, 0]
goal: etsshand gets stuck Upotentmlzesoluƒ–‘
bounds: [08, 20, 0]
goal: [36, 20]# A U-shand]
goal: [35, 20]# A U-shand getsshand gets st.
name: unul_trap
robot: ../robU-shand g#goal# A Upmn_8, 20, 0]
goal: etsshand gets stuck Upotentmlzesoluƒ–‘
bounds: [0, 0, 45, 40]
start: [8, 20, 0]
goal: [36, 20]# A U-shand]
goal: [35, 20]# A U-shand getsshand gets st.
name: unul_trap
robot: ../robU-shU-shand]
goal: [35, 20]# A U-shand getsshand gets st.
name: unul_trap
robot: ../robU-shand g#goal# A Upmn_8, 20, 0]
goal: etsshand gets stuck Upotentmlzesoluƒ–‘
bounds: [0, 0, 45, 40]
start: [8, 20, 0]
goal: [36, 20]# A U-shand]
goal: [35, 20]# A U-shand getsshand gets st.
name: unul_trap
robot: ../robU-shand g#goal# A Upmn_tol]
goal_tolerance_m: 0.5
#bsets stuck.
name: u+ul_trap
robot: ../ruck.
name: u+ul_trap
robot: ../robotot/{ukani2
obstacles:
  - {name: back, box: {center: [11, 20],[18, 15], size: [8, 0.4], height: 2}}
