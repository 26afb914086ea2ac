# A heavy Mecanum AGV, 1.5 m long, of the 300 kg class used to move carts and racks in
# factories, written from spec sheets of that class. SI units; each line says where its
# figure comes from.
name: heavy_agv
# 1.5 m x 0.9 m x 0.45 m body (spec sheets of 300 kg-class Mecanum AGVs, rounded).
footprint_length_m: 1.5
footprint_width_m: 0.9
footprint_height_m: 0.45
# 250 mm Mecanum wheels (10-inch industrial wheels).
wheel_radius_m: 0.125
# Wheel centres inside the body corners.
half_track_m: 0.33
half_wheelbase_m: 0.55
# 300 kg without load.
mass_kg: 300.0
# I_z of a uniform 1.5 m x 0.9 m slab of 300 kg: m (L^2 + W^2) / 12.
yaw_inertia_kgm2: 76.5
# I_w of a 12 kg wheel of radius 0.125 m taken as a disc: 0.5 m r^2.
wheel_inertia_kgm2: 0.09375
# Chosen so that tau_max gives a top speed of tau_max r / mu_k = 0.8 m/s (AGVs of this class
# are rated 0.6 to 1 m/s).
wheel_friction_Nms: 7.8
# Per-wheel torque of a geared servo drive at the wheel, 50 N m.
max_wheel_torque_Nm: 50.0
# 1 m/s rim speed at the wheel radius: 8 rad/s.
max_wheel_speed_radps: 8.0
# 50 N m at 25 A through the gearbox.
torque_constant_NmA: 2.0
