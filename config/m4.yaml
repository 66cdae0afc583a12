# M4 ground-aerial morphing robot (Sihite et al., "Demonstrating Autonomous 3D Path Planning on a
# Novel Scalable UGV-UAV Morphing Robot", Table I). SI units; every value can be overridden.
#
# The paper gives no power figures. The defaults below are derived from physics (see the
# comments in each block and `morphnav profile`); replace them with measured values with the
# optional `power_w` / `energy_j` keys.

robot:
  name: m4
  mass_kg: 6.0                      # Table I, all components
  gravity_mps2: 9.80665
  ugv_size_m: [0.70, 0.35, 0.35]    # length x width x height, Table I
  uas_size_m: [0.70, 0.70, 0.30]
  mip_size_m: [1.00, 0.50, 0.30]
  wheel_diameter_m: 0.25            # the shrouded propellers are the wheels
  wheel_motors: 4
  rotor_motors: 4
  joint_servos: 8
  max_thrust_per_rotor_kgf: 2.2     # 4 x 2.2 kgf ~ 9 kg thrust for 6 kg (T/W ~ 1.5)

ground:                             # UGV mode (skid steer)
  cruise_speed_mps: 0.4             # v_g of the energy model
  max_speed_mps: 0.5
  max_reverse_speed_mps: 0.2
  max_yaw_rate_rps: 1.0
  max_accel_mps2: 0.5
  max_yaw_accel_rps2: 2.0
  track_width_m: 0.30

air:                                # UAS mode (quadrotor, ArduCopter guided mode)
  cruise_speed_mps: 1.0             # v_f of the energy model (slow indoor flight)
  max_speed_mps: 2.0
  climb_rate_mps: 0.75
  descent_rate_mps: 0.5
  max_accel_mps2: 1.5
  max_yaw_rate_rps: 1.0
  takeoff_altitude_m: 1.8           # fixed flight height (paper: "a fixed height"); clears the
                                    # 1 m wall with the 0.5 m UAS sphere
  max_altitude_m: 3.5

battery:                            # 6S 4000 mAh LiPo: 22.2 V x 4 Ah = 88.8 Wh = 319.68 kJ
  cells: 6
  capacity_mah: 4000
  nominal_cell_voltage_v: 3.7
  usable_fraction: 0.8
  reserve_fraction: 0.2             # no take-off below this state of charge

camera:                             # Intel RealSense D455 depth + aligned colour (the M4's camera)
  width: 640                        # pixels; D455 depth modes 160x120 .. 848x480
  height: 480
  rate_hz: 15
  hfov_rad: 1.5184                  # 87 deg depth field of view
  vfov_rad: 1.0123                  # 58 deg
  min_range_m: 0.4                  # D455 ideal range
  max_range_m: 6.0
  depth_noise_coeff: 0.002          # sigma(z) = k z^2 (stereo), 1/m: 3.2 cm at 4 m
  mount_offset_m: [0.35, 0.0, 0.25] # optical centre in body FLU: front of the body
  mount_pitch_rad: 0.0              # positive looks down

energy:
  hover:
    # Momentum theory: P_ideal = T^1.5 / sqrt(2 rho A), T = m g = 58.84 N,
    # A = 4 x pi (0.12 m)^2 = 0.181 m^2  ->  P_ideal = 678 W.
    # P_f = P_ideal / (figure_of_merit x electrical_efficiency) = 678 / (0.7 x 0.85) = 1139 W.
    rotor_diameter_m: 0.24          # propeller inside the 0.25 m shroud
    figure_of_merit: 0.7
    electrical_efficiency: 0.85
    air_density_kgpm3: 1.225
    # power_w: 1200                 # uncomment to use a measured hover power
  drive:
    # P_m = C_rr m g v_g / eta + n_wheels x motor loss + n_servos x holding power
    #     = 0.05 x 58.84 x 0.4 / 0.6 + 4 x 4.0 + 8 x 0.5 = 1.96 + 16 + 4 = 21.96 W.
    rolling_resistance: 0.05        # effective, incl. skid-steer scrub on an indoor floor
    drivetrain_efficiency: 0.6
    wheel_motor_loss_w: 4.0         # per wheel motor
    joint_hold_power_w: 0.5         # per joint servo, holding the UGV posture
    # power_w: 25
  morph:
    # C_t = n_servos x servo power x morph time: 8 x 8 W x 3 s = 192 J (to UAS),
    # 8 x 6 W x 3 s = 144 J (to UGV, gravity helps).
    to_uas:
      servo_power_w: 8.0
      time_s: 3.0
      # energy_j: 200
    to_ugv:
      servo_power_w: 6.0
      time_s: 3.0
