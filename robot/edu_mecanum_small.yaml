# A small educational Mecanum kit (ROS teaching-robot class, about 0.3 m long), written from
# typical kit spec sheets: 80 mm Mecanum wheels on 37 mm DC gearmotors. SI units; each line
# says where its figure comes from.
name: edu_mecanum_small
# Chassis about 0.30 m x 0.26 m x 0.20 m (kit spec sheets of this class, rounded).
footprint_length_m: 0.30
footprint_width_m: 0.26
footprint_height_m: 0.20
# 80 mm Mecanum wheels.
wheel_radius_m: 0.04
# Wheel centres 0.10 m from each body axis: wheels at the chassis corners, inset by half a wheel.
half_track_m: 0.10
half_wheelbase_m: 0.10
# Kit with battery and a small computer: about 5 kg.
mass_kg: 5.0
# I_z of a uniform 0.30 m x 0.26 m slab of 5 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 0.0657
# I_w of a 0.1 kg wheel of radius 0.04 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.00008
# Chosen so that tau_max gives a top speed of tau_max r / mu_k = 0.6 m/s (kit spec sheets
# quote 0.5 to 1 m/s).
wheel_friction_Nms: 0.02
# Rated torque of a 37 mm gearmotor at the wheel, about 3 kg cm.
max_wheel_torque_Nm: 0.3
# 190 rpm gearmotor no-load speed: 20 rad/s = 0.8 m/s rim speed.
max_wheel_speed_radps: 20.0
# 0.3 N m at the 1.5 A rated current, through the gearbox.
torque_constant_NmA: 0.2
