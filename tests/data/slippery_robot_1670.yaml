# A slippery robot drawn by tests/test_random_robots.cpp (seed default, robot 1670): its wheel
# friction slows the yaw rate at a fifth of the twist loop's K.
name: random_1670
footprint_length_m: 0.24417185577301159
footprint_width_m: 0.22399862493150952
footprint_height_m: 0.052687176314808404
wheel_radius_m: 0.034431130496877752
half_track_m: 0.098226860267003654
half_wheelbase_m: 0.087654797389628045
mass_kg: 6.9416903613308305
yaw_inertia_kgm2: 0.063513735900555882
wheel_inertia_kgm2: 2.2578697790072238e-05
wheel_friction_Nms: 0.00096294054862570587
max_wheel_torque_Nm: 0.068609578250600559
max_wheel_speed_radps: 85.500079956361716
torque_constant_NmA: 0.0028087280825059703
