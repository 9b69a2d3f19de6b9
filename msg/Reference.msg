# Position [m] and heading [rad, CCW from +x] reference in the frame of the active estimator.
geometry_msgs/Point position
float64 heading
