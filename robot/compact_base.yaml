# A compact indoor Mecanum base, 0.4 m square, of the kind sold as a research platform for
# small arms and sensors. SI units; each line says where its figure comes from.
name: compact_base
# 0.40 m x 0.36 m x 0.25 m chassis (research-platform spec sheets of this class, rounded).
footprint_length_m: 0.40
footprint_width_m: 0.36
footprint_height_m: 0.25
# 100 mm Mecanum wheels.
wheel_radius_m: 0.05
# Wheel centres inset by half a wheel from the chassis corners.
half_track_m: 0.14
half_wheelbase_m: 0.15
# About 12 kg with battery.
mass_kg: 12.0
# I_z of a uniform 0.40 m x 0.36 m slab of 12 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 0.2896
# I_w of a 0.25 kg wheel of radius 0.05 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.0003125
# Chosen so that tau_max gives a top speed of tau_max r / mu_k = 0.6 m/s.
wheel_friction_Nms: 0.05
# Wheel torque limit of a small brushed gearmotor, 0.6 N m.
max_wheel_torque_Nm: 0.6
# 15 rad/s = 0.75 m/s rim speed (gearmotor no-load speed).
max_wheel_speed_radps: 15.0
# 0.6 N m at 2 A, through the gearbox.
torque_constant_NmA: 0.3
