"""The embedded multi-UAV simulator (ROS-free core; the ROS adapter is wall_building.ros)."""
