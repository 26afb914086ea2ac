# A slippery robot drawn by tests/test_random_robots.cpp (seed default, robot 1588): its wheel
# friction slows the yaw rate at a fifth of the twist loop's K.
name: random_1588
footprint_length_m: 0.2242167327512247
footprint_width_m: 0.14634366791019332
footprint_height_m: 0.054632442790773027
wheel_radius_m: 0.042339514426528509
half_track_m: 0.056236028184485254
half_wheelbase_m: 0.069768851949083832
mass_kg: 3.6542426097087
yaw_inertia_kgm2: 0.0218309363536347
wheel_inertia_kgm2: 4.0282467150340117e-05
wheel_friction_Nms: 0.0009095904438111668
max_wheel_torque_Nm: 0.060988801720044339
max_wheel_speed_radps: 80.461005897778435
torque_constant_NmA: 0.010438597677232401
