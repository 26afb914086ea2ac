# A Clearpath Ridgeback-like base. Dimensions and wheel radius from the ridgeback_description
# URDF (chassis 0.960 m x 0.793 m, wheel radius 0.0759 m); mass and speed from Clearpath's
# spec sheet (135 kg, 1.1 m/s); the rest are estimates, each line says which.
name: clearpath_ridgeback_like
footprint_length_m: 0.96
footprint_width_m: 0.793
# Deck height of the URDF (0.28 m) plus the wheels' ground clearance, rounded.
footprint_height_m: 0.30
wheel_radius_m: 0.0759
# Wheel centres: estimate, inside the chassis corners.
half_track_m: 0.28
half_wheelbase_m: 0.32
mass_kg: 135.0
# I_z of a uniform 0.96 m x 0.793 m slab of 135 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 17.44
# I_w of a 3 kg wheel of radius 0.0759 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.00864
# Chosen so that tau_max gives the spec sheet's 1.1 m/s: tau_max r / mu_k = 1.1.
wheel_friction_Nms: 1.38
# Per-wheel torque at the wheel: estimate for the platform's 135 kg and payload class.
max_wheel_torque_Nm: 20.0
# 1.5 m/s rim speed at the wheel radius: 19.8 rad/s.
max_wheel_speed_radps: 19.8
# Estimate: 20 N m at 40 A through the gearbox.
torque_constant_NmA: 0.5
