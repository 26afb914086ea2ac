# A KUKA youBot omnidirectional base, written from its public spec sheet. SI units; each line
# says where its figure comes from. Its wheels are light for their damping: its stable RK4 step
# (9.4 ms) is below the 10 ms step of heavier robots, so its runs take three sub-steps per
# 20 ms control period.
name: kuka_youbot_base_like
# Base 0.58 m x 0.38 m x 0.14 m (spec sheet).
footprint_length_m: 0.58
footprint_width_m: 0.38
footprint_height_m: 0.14
# 100 mm Mecanum wheels.
wheel_radius_m: 0.05
# Wheel centres at +-0.228 m along and +-0.158 m across the base (spec sheet).
half_wheelbase_m: 0.228
half_track_m: 0.158
# 20 kg base (spec sheet).
mass_kg: 20.0
# I_z of a uniform 0.58 m x 0.38 m slab of 20 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 0.8013
# I_w of a 0.4 kg wheel of radius 0.05 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.0005
# Viscous wheel friction at the wheel (spec-sheet motor and gearbox figures).
wheel_friction_Nms: 0.206
# Peak wheel torque through the gearbox.
max_wheel_torque_Nm: 3.3
# Wheel speed limit: 16 rad/s = 0.8 m/s rim speed.
max_wheel_speed_radps: 16.0
# Motor torque constant through the gearbox.
torque_constant_NmA: 0.871
