# mission/heartbeat: liveness and state of one UAV, sent by its relay node at a fixed wall-clock
# rate and shared with the team (paper Sec. 4.2: the MPC diagnostics used as a "heartbeat").
# A UAV whose heartbeats stop for the relay's heartbeat timeout is considered gone.
Header header                 # stamp: the sender's ROS time; frame_id: world
string uav_name
uint32 count                  # heartbeats sent since the relay node started (gaps = losses)
string state                  # control_manager state (ControlDiagnostics.STATE_*), UNKNOWN if none
bool flying_normally
string mission_state          # state of the mission state machine ('' when not published)
geometry_msgs/Point position  # [m] world frame, from estimation_manager/odom_main
bool has_position
geometry_msgs/Point target    # [m] world frame: the current target (grasp / place position),
bool has_target               #     used for the 5 m exclusion zone of the detection map
float32 battery               # [0..1] remaining charge, -1 when unknown
