"""ROS adapters (rospy nodes) over the ROS-free modules of wall_building."""
