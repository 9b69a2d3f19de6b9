# The embedded simulator's world node (/sim_world).  Units in brackets.
physics_dt: 0.005            # [s] fixed physics step (200 Hz); the controller runs at 100 Hz inside
                             # (paper Sec. 3.1: "corrections ... at a rate of approximately 100 Hz")
max_real_time_factor: 1.0    # [-] 0 = as fast as possible; 1 = real time
uav_names: [uav1, uav2, uav3]
# Publication rates [Hz] of the topics a real UAV's drivers/control system publish.
rates:
  clock: 200.0               # /clock; the physics rate: every step
  world_state: 200.0         # /sim/world_state: the physics rate (cached serialisation keeps it cheap)
  odom: 100.0                # estimation_manager/odom_main (MRS UAV System: 100 Hz)
  ground_truth: 100.0        # /sim/<uav>/ground_truth
  tf: 200.0                  # world -> <uav>/fcu (estimate) and -> <uav>/fcu_truth: the physics
                             # rate, so a camera frame (stamped on a physics step) always has its tf
  imu: 100.0                 # imu (Pixhawk 4 streams attitude/IMU to the NUC at ~100 Hz)
  garmin: 100.0              # garmin/range (LIDAR-Lite v3 up to ~500 Hz; 100 Hz used)
  diagnostics: 10.0          # control_manager/diagnostics, mass_estimate, control_error
  gripper: 20.0              # gripper/state
  battery: 1.0               # battery/state
# Lockstep (docs/simulator.md): the world never runs more than a consumer's max_lag ahead of the
# last stamp that consumer acknowledged on /sim/lockstep/ack; a consumer silent for this long (real
# time) is dropped with an error and a LOCKSTEP event, since the run is then no longer repeatable.
lockstep_timeout: 20.0       # [s] real time
# /clock, /tf, /sim/world_state and the 100 Hz UAV topics are written directly from the stepping
# thread (ros/direct_publisher.py), so a subscriber that stops reading (a stopped process) stalls
# the simulation once its socket buffer is full; a publication slower than this is warned about.
# Chosen: a normal step publishes in well under 1 ms.
publish_stall_warning: 2.0   # [s] real time
