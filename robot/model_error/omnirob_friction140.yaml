# Model error for --plant-robot (README, Any robot): the omniRob on carpet: wheel friction +40 %.
# Everything else is robot/kuka_omnirob.yaml; simulate it with --robot robot/kuka_omnirob.yaml.
# KUKA omniRob-like robot parameters (SI units). The paper (Alshorman et al.) uses the
# CoppeliaSim omniRob model but prints no numbers, so these are our estimates; each line
# says where it comes from. Field names carry their unit.
name: omnirob_friction140
# Footprint: the omniRob platform is about 1.2 m long and 0.7 m wide (KUKA product sheet
# figures, rounded); height of the base without arm about 0.6 m.
footprint_length_m: 1.2
footprint_width_m: 0.7
footprint_height_m: 0.6
# Mecanum wheels of about 0.2 m diameter (CoppeliaSim omniRob model, rounded).
wheel_radius_m: 0.1
# a: wheel centre to the body x axis (half track), b: to the body y axis (half wheelbase);
# wheels sit inside the footprint corners.
half_track_m: 0.28
half_wheelbase_m: 0.39
# Mass of the base without manipulator; estimate for an industrial platform of this size.
mass_kg: 150.0
# I_z of a uniform 1.2 m x 0.7 m slab of 150 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 24.1
# I_w of a 5 kg wheel of radius 0.1 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.025
# Viscous wheel-ground friction mu_k (paper's D_w = mu_k I). Chosen so that tau_max gives a
# top speed of tau_max r / mu_k = 1 m/s, near the omniRob's rated speed.
wheel_friction_Nms: 1.4  # model error: +40 % (1.0 believed)
# Per-wheel torque limit at the wheel (after the gearbox); estimate.
max_wheel_torque_Nm: 10.0
# Optional wheel speed limit [rad/s]; 0 disables it. 15 rad/s = 1.5 m/s rim speed.
max_wheel_speed_radps: 15.0
# K of eq. (7): wheel torque per motor ampere, through the gearbox; estimate.
torque_constant_NmA: 0.5
