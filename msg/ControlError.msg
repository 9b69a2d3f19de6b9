# control_manager/control_error: tracking error of the estimate vs. the reference
Header header
geometry_msgs/Vector3 position_error   # reference - estimate, world [m]
float64 tilt_error                     # angle between desired and actual body z axis [rad]
float64 heading_error                  # [rad]
