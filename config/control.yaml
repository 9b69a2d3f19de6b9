# The MRS-UAV-System stand-in of the simulated UAV: SE(3) controller, mass estimator, reference
# tracker (MPC-tracker stand-in) with named constraint sets, take-off/landing, estimators, safety.
# Read by wall_building.sim.uav.load_uav_params (merged with uav_dynamics.yaml).
# Sources: MRS = ctu-mrs/mrs_uav_controllers config/default/se3.yaml, ctu-mrs/mrs_uav_trackers
# config/uav/t650/landoff_tracker.yaml and config/default/landoff_tracker.yaml, ctu-mrs/
# mrs_uav_managers config/default/uav_manager.yaml; "chosen" = no published value.

se3:                         # geometric tracking controller on SE(3) (paper Sec. 3.3, [6]); the position
                             # gains are accelerations per error and are scaled by the mass estimate (paper Sec. 6.3)
  kp_horizontal: 3.0         # [1/s^2] MRS se3 horizontal kp 3.0
  kv_horizontal: 2.5         # [1/s] MRS 2.0; chosen a little higher (damping with the 50 ms motor lag)
  ka_horizontal: 1.0         # [-] acceleration feed-forward gain, MRS ka 1.0
  jerk_feedforward_lead: 0.15  # [s] acceleration feed-forward taken this far ahead along the reference jerk
                             # (~ attitude lag 1/kq + motor lag; stands in for the MRS jerk feed-forward); chosen
  kp_vertical: 15.0          # [1/s^2] MRS vertical kp 15.0
  kv_vertical: 8.0           # [1/s] MRS vertical kv 8.0
  ka_vertical: 1.0           # [-] MRS ka 1.0
  kq_roll_pitch: 6.0         # [1/s] attitude gain -> body-rate command; MRS kq 5.0, chosen 6.0
  kq_yaw: 3.0                # [1/s] chosen (heading loop slower than tilt)
  kiw: 0.3                   # [1/s^3] world-frame horizontal integral (wind); MRS kiw 0.1, chosen 0.3
  kiw_limit: 3.0             # [m/s^2] integral saturation per axis; chosen
  max_tilt: 0.6              # [rad] tilt of the desired thrust vector; chosen (~35 deg)
  thrust_saturation: 0.9     # [-] of max thrust, MRS throttle_saturation 0.9

mass_estimator:              # the vertical integral of the SE(3) controller IS the mass estimate (paper Sec. 6.3)
  km: 4.0                    # [kg/(m s)] dm/dt per vertical position error; MRS default 1.0, chosen 4.0 so
                             # that a 1 kg brick is estimated within ~3 s (issue 2: "within a few seconds")
  km_limit: 3.0              # [kg] |mass estimate - nominal| bound; MRS km_lim 3.0 ("at least 1/2 of the
                             # UAV's mass to allow landing detection")

tracker:                     # reference generation (MPC-tracker stand-in)
  position_gain: 1.5         # [1/s] speed per position error near the goal; chosen
  velocity_gain: 6.0         # [1/s] acceleration per velocity error (4 x position_gain: critical damping)
  braking_fraction: 0.5      # [-] of the acceleration limit planned for braking (margin for the jerk limit)
  heading_gain: 2.0          # [1/s] heading rate per heading error; chosen
  max_trajectory_points: 5000  # [-] longest accepted trajectory; chosen
  max_trajectory_dt: 10.0    # [s] largest accepted sampling step; chosen
  goal_tolerance: 0.01       # [m] the tracker has reached its goal (has_goal false) within this; chosen

constraints:                 # named sets for set_constraints(name) [m/s, m/s^2, m/s^3, rad/s, rad/s^2]
  default: medium
  sets:
    slow:                    # grasping/placing: paper Sec. 8.5 descending speed 0.25 m/s; 1 m/s horiz (issue 2)
      horizontal_speed: 1.0
      horizontal_acceleration: 1.0
      horizontal_jerk: 5.0
      ascending_speed: 0.5
      ascending_acceleration: 1.0
      descending_speed: 0.25
      descending_acceleration: 0.5
      vertical_jerk: 5.0
      heading_speed: 0.5
      heading_acceleration: 1.0
    medium:                  # transfers between stack and wall; chosen
      horizontal_speed: 2.0
      horizontal_acceleration: 1.5
      horizontal_jerk: 10.0
      ascending_speed: 1.0
      ascending_acceleration: 1.5
      descending_speed: 1.0
      descending_acceleration: 1.0
      vertical_jerk: 10.0
      heading_speed: 1.0
      heading_acceleration: 2.0
    fast:                    # scanning: paper Sec. 5.1 speed 3 m/s, a_max 2 m/s^2
      horizontal_speed: 3.0
      horizontal_acceleration: 2.0
      horizontal_jerk: 20.0
      ascending_speed: 2.0
      ascending_acceleration: 2.0
      descending_speed: 1.5
      descending_acceleration: 1.5
      vertical_jerk: 20.0
      heading_speed: 1.5
      heading_acceleration: 2.0

landoff:                     # take-off / landing profiles (MRS LandoffTracker + UavManager)
  takeoff_height: 2.5        # [m] body-origin height above the surface it stood on (issue 2; MRS default 1.0)
  takeoff_speed: 0.5         # [m/s] MRS t650 landoff_tracker takeoff_speed 0.5
  takeoff_acceleration: 1.0  # [m/s^2] MRS t650 takeoff_acceleration 1.0
  rampup_time: 1.33          # [s] motor spool-up before the reference rises; MRS rampup speed 0.75 1/s
  max_position_difference: 0.5  # [m] take-off reference at most this above the estimate (MRS 0.5)
  landing_speed: 0.5         # [m/s] MRS t650 landing_speed 0.5
  landing_acceleration: 0.3  # [m/s^2] MRS t650 landing_acceleration 0.3
  elanding_speed: 1.0        # [m/s] MRS t650 elanding_speed 1.0
  elanding_acceleration: 1.0 # [m/s^2] MRS t650 elanding_acceleration 1.0
  landing_reference_depth: 0.5  # [m] landing reference at most this below the estimate; chosen (MRS 1.0)
  cutoff_mass_factor: 0.5    # [-] touch-down when mass estimate < factor * nominal (MRS uav_manager 0.5)
  cutoff_timeout: 0.3        # [s] ... for this long; chosen
  still_speed: 0.05          # [m/s] alternative touch-down: |vertical speed| below this ...; chosen
  still_timeout: 2.0         # [s] ... for this long while the reference is >= 0.3 m below; chosen
  home_tolerance: 0.3        # [m] land_home starts descending within this of home; chosen
  disarm_on_touchdown: true  # motors off after a landing (issue 2); MRS uav_manager landing.disarm is
                             # false by default (then the motors stay at idle as at the start)

estimation:                  # estimators the controller flies on (paper Sec. 3.2: GPS, optic flow, brick)
  default: GPS
  fallback: OPTFLOW          # where an unhealthy BRICK estimator falls back to (paper Sec. 3.2)
  gps:
    rate: 10.0               # [Hz] NEO-M8N navigation rate (datasheet up to 10 Hz, 5 Hz typical)
    drift_sigma: 0.7         # [m] Gauss-Markov drift per horizontal axis; chosen within the NEO-M8N 2.5 m CEP
    drift_tau: 300.0         # [s] drift correlation time; chosen
    white_sigma: 0.07        # [m] white noise of a fix per horizontal axis; chosen
    fusion_time_constant: 1.0  # [s] 1/omega of the IMU/GPS 2nd-order complementary filter (the MRS lateral
                             # KF); chosen
    vertical_drift_sigma: 0.05 # [m] barometer+Garmin fused height drift; chosen (Garmin +-2.5 cm)
    vertical_drift_tau: 30.0 # [s] chosen
    vertical_white_sigma: 0.02 # [m] chosen (Garmin LIDAR-Lite v3 +-2.5 cm)
    heading_sigma: 0.01      # [rad] compass/heading estimate drift; chosen
    heading_tau: 300.0       # [s] chosen
  optflow:                   # mvBlueFOX optic flow scaled by the Garmin height
    velocity_bias_sigma: 0.01  # [m/s] Gauss-Markov velocity bias per horizontal axis; chosen
    velocity_bias_tau: 30.0  # [s] chosen
    scale_error_sigma: 0.01  # [-] flow scale error (height error / height), fixed per run; chosen
    velocity_white_sigma: 0.02 # [m/s] chosen
    rate: 20.0               # [Hz] bias process update; mvBlueFOX at 20 fps (paper Sec. 2)
  brick:                     # UAV pose in a brick's frame from visual detection (paper Sec. 6.2)
    timeout: 0.5             # [s] no measurement for this long -> unhealthy -> fallback (issue 2)
    fusion_time_constant: 0.3  # [s] 1/omega of the IMU/measurement 2nd-order complementary filter; chosen
                             # (0.15 s let 2 cm detection noise shake the UAV at 0.15 rad/s rms)
    heading_time_constant: 0.3 # [s] same for heading; chosen

safety:
  min_height: 0.5            # [m] lowest reference z in the GPS/OPTFLOW frame (issue 2)
  max_height: 18.0           # [m] highest reference z in the GPS/OPTFLOW frame (issue 2; arena 20 m high)
  min_height_brick: 0.0      # [m] lowest reference z in the BRICK frame (z relative to the brick's frame
                             # origin, so grasping can descend onto it); chosen
  max_height_brick: 10.0     # [m] chosen
  failsafe_tilt: 1.5708      # [rad] true tilt above which the UAV is lost (crash); MRS tilt_angle_failsafe 90 deg
