# Planning parameters of the mission (wall_building.planning; load_planning_config).
# Units in the comments; sources: the paper's sections, else "project choice".
scan:                          # scanning path of UAV1 (paper Sec. 5.1, Fig. 21)
  altitude: 4.5                # [m] scanning altitude (Sec. 5.1: RealSense depth quality)
  fov_across_deg: 87.0         # [deg] RealSense D435 depth FOV across the lanes (Sec. 2: ~90 x 58 deg;
  fov_along_deg: 58.0          # [deg]   datasheet 87 x 58 deg); along the lanes
  overlap: 0.2                 # [-] share of the footprint width seen by two lanes (project choice)
  coverage_height: 1.7         # [m] footprint sized on the wall-top plane (1.7 m base, Sec. 1.2)
  safety_margin: 2.0           # [m] path distance from the net (project choice)
  coverage_inset: 1.0          # [m] strip along the net that need not be seen at the wall top:
                               #     structures are >= 1 m inside the net (arena STRUCTURE_BORDER_MARGIN)
  v_turn: 1.5                  # [m/s] turning speed v_t (Sec. 5.1)
  a_max: 2.0                   # [m/s^2] maximal acceleration (Sec. 5.1); rho = v_t^2 / a_max = 1.125 m
  v_scan: 3.0                  # [m/s] scanning speed on the lanes (Sec. 5.1)
  dt: 0.2                      # [s] sampling of the trajectory for control_manager/trajectory_reference
  ds: 0.05                     # [m] internal path sampling (speed profile, coverage check)
  sweep_heading_deg: null      # [deg] lane direction; null = best edge direction of the border
  body_yaw_deg: 90.0           # [deg] the UAV's heading from the lane direction: the D435's wide image
                               #     axis (image x) lies along body x (uav_frames.yaml rgbd: the place
                               #     detection wants the channel along it, Sec. 7.1) and must lie across
                               #     the lanes (fov_across): the lanes are flown sideways (test_scan_planner
                               #     checks it against the mount)
split:                         # task split (paper Sec. 4, 4.2, Fig. 7a)
  uav_names: [uav1, uav2, uav3]   # UAV1..UAV3: channels 0..2, stack parts low / middle / high end
  altitudes: [3.0, 4.0, 5.0]   # [m] flight altitude between stack and channel per UAV (Sec. 4.2)
  orange_carrier: uav2         # carries the ORANGE channel 3 once channels 0-2 are done (project
                               #   choice: UAV2 flies last, after UAV1 and UAV3 landed, Sec. 4)
  swap_parts: true             # swap the parts of UAV1 and UAV3 when shorter (Sec. 4.2)
  wall_height: 1.7             # [m] channel floor height (Sec. 1.2)
plan_state:                    # execution of a plan (Sec. 4.1 states S7, S10, S11)
  ban_time: 30.0               # [s] a grasp position that failed is avoided this long (project choice)
  max_attempts: 5              # failures of one brick before it is abandoned (project choice)
