# Simulated multirotor: airframe, motors, Pixhawk rate loop, wind, on-board sensors, battery.
# Read by wall_building.sim.uav.load_uav_params (merged with control.yaml); every number has its
# unit and its source.  "chosen" = no published value found; the reasoning is given instead.
simulation:
  physics_dt: 0.005          # [s] 200 Hz physics (issue 2; same as sim.yaml physics_dt)
  control_rate: 100.0        # [Hz] estimator + tracker + SE(3) controller rate (paper Sec. 3.1:
                             # "corrections ... at a rate of approximately 100 Hz")

dynamics:
  mass: 3.5                  # [kg] Tarot 650 Sport + 4x Tarot 4114/320Kv + 15" props + NUC8i7BEH +
                             # RealSense + mvBlueFOX + Garmin + magnet gripper + 6S battery (issue 2:
                             # "about 3.5 kg"; paper Sec. 6.3: UAV:brick mass ratio ~3:1, bricks 1 kg)
  inertia: [0.075, 0.075, 0.13]  # [kg m^2] body Jxx, Jyy, Jzz; chosen: 4 motor+prop (~0.13 kg) at
                             # 0.325 m + 2 kg of avionics/battery near the centre (+-30 %)
  motor_arm: 0.23            # [m] motor x and y offset in the X layout: 650 mm wheelbase / 2 * cos45
                             # (Tarot 650 datasheet; uav_frames.yaml puts the RealSense under a motor at 0.23)
  thrust_to_weight: 3.0      # [-] max total thrust / (mass g) (issue 2); 25.8 N = 2.6 kgf per motor,
                             # the order advertised for 4114-class 320 Kv motors with 15" props on 6S
  motor_time_constant: 0.05  # [s] first-order rotor thrust lag; chosen (15" props: 40-80 ms typical)
  idle_thrust_fraction: 0.02 # [-] per-motor thrust when armed and landed / motor minimum; chosen
  yaw_moment_coefficient: 0.016  # [m] rotor drag torque / thrust; chosen (typical 0.01-0.02 for 15" props)
  drag_linear: [0.3, 0.3, 0.4]   # [N s/m] linear (rotor/induced) drag per body-agnostic world axis; chosen
  drag_quadratic: 0.08       # [N s^2/m^2] 0.5 rho Cd A with A ~0.13 m^2, Cd ~1; chosen
  extra_mass_arm: 0.42       # [m] a carried brick's centre below the body origin (magnet face 0.32,
                             # uav_frames.yaml, + half the 0.2 m brick height, paper eq. 7); used for
                             # the extra roll/pitch inertia m_extra * arm^2 of a carried brick
  gravity: 9.81              # [m/s^2]

pixhawk:                     # the attitude-rate loop of the PixHawk 4 (paper Sec. 2), run at the physics rate
  rate_p: [30.0, 30.0, 5.0]  # [1/s] angular-acceleration command per rate error (roll, pitch, yaw), applied
                             # through the NOMINAL inertia (the PixHawk does not know a carried brick);
                             # chosen: still well damped with a 2 kg brick (roll inertia x3); 15 1/s
                             # made the loop oscillate with a brick (tested)
  rate_i: [20.0, 20.0, 2.0]  # [1/s^2] rate-error integral gain; chosen (PX4 MC_ROLLRATE_I/P ~ 0.7-1.3 1/s)
  rate_i_limit: [30.0, 30.0, 3.0] # [rad/s^2] integral authority: ~0.3 of the roll/pitch authority at hover
                             # (PX4 MC_RR_INT_LIM 0.3 of full); chosen
  max_rate: [3.5, 3.5, 2.0]  # [rad/s] commanded body-rate saturation; chosen (PX4 MC_ROLLRATE_MAX 220 deg/s)

wind:                        # mean wind + Ornstein-Uhlenbeck gusts, world frame
  mean_speed: 1.5            # [m/s] chosen (light breeze; issue 2 asks for 0-3 m/s)
  mean_direction: 0.785      # [rad] direction the air moves toward, CCW from +x; chosen
  gust_sigma_horizontal: 0.5 # [m/s] per horizontal axis; chosen
  gust_sigma_vertical: 0.15  # [m/s] chosen
  gust_time_constant: 4.0    # [s] chosen
  update_rate: 20.0          # [Hz] gust process update (exact discretisation, so rate-independent); chosen

ground_fallback:             # simple ground for unit tests WITHOUT the environment; the world gives real
  standalone_ground: false   # contact forces, so this stays false there.  True: penalty contacts on the
                             # four feet against z = ground_z whenever the Interaction has contact=False
  stiffness: 3000.0          # [N/m] per foot; chosen (3 mm static sag; stable at the 5 ms step)
  damping: 40.0              # [N s/m] per foot; chosen (roll/pitch mode zeta ~0.7 explicit-stable)
  friction: 0.8              # [-] Coulomb coefficient on the feet; chosen
  friction_stiffness: 500.0  # [N/m] per foot, stick-slip anchor spring; chosen (the feet are 0.42 m
                             # below the body origin: stiffer makes the explicit pitch mode unstable)
  friction_damping: 10.0     # [N s/m] tangential viscous term, capped with the spring by friction * normal

sensors:
  imu:                       # PixHawk 4 (ICM-20689/BMI055), as streamed to the NUC
    gyro_sigma: 0.005        # [rad/s] white; chosen incl. vibration (ICM-20689 density 0.004 dps/rtHz)
    accel_sigma: 0.05        # [m/s^2] white; chosen incl. vibration (ICM-20689 density 100 ug/rtHz)
    orientation_sigma: 0.002 # [rad] attitude estimate noise per axis; chosen
  garmin:                    # Garmin LIDAR-Lite v3 (datasheet: 5 cm - 40 m, +-2.5 cm at > 1 m)
    min_range: 0.1           # [m] we use 0.1-36 m (issue 2)
    max_range: 36.0          # [m]
    sigma: 0.02              # [m] at >= 1 m (datasheet +-2.5 cm)
    sigma_near: 0.05         # [m] below 1 m (datasheet: accuracy degrades below 1 m); chosen value
    rate: 100.0              # [Hz] ray-cast rate inside UavSim.step (sim.yaml rates.garmin = 100 Hz)
  battery:                   # one 6S LiPo; chosen capacity (not in the paper): 8000 mAh
    cells: 6                 # [-] 6S (issue 2)
    capacity: 8.0            # [Ah] chosen
    initial_charge: 1.0      # [-] state of charge at start (25.2 V full)
    internal_resistance: 0.02  # [ohm] pack; chosen
    avionics_power: 50.0     # [W] NUC8i7BEH (28 W TDP) + cameras + PixHawk + Garmin; chosen
    air_density: 1.18        # [kg/m^3] ~25 C sea level
    prop_diameter: 0.381     # [m] 15" propellers (paper Sec. 2)
    figure_of_merit: 0.6     # [-] rotor efficiency (momentum theory P = T^1.5 / sqrt(2 rho A) / FM); chosen
    drive_efficiency: 0.8    # [-] motor + ESC (BLHeli32 51A); chosen
