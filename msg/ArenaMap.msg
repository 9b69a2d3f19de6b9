# Topological map of the arena made by the scanning UAV and shared with the team (paper Sec. 4.2,
# 5.5).  World frame; metres, radians.
Header header                         # frame_id: world; stamp: newest detection used
MapChannel[] channels                 # exactly 4, channels[i].index == i, in W order (3 = ORANGE)
BrickLine[] lines                     # one per brick colour found in the UAV stack (0..4), any order
geometry_msgs/Polygon uav_stack       # corners [m] of the UAV brick stack area, counter-clockwise, z = 0
geometry_msgs/Point uav_stack_center  # [m] centre of that area (arena format uav_stack.center)
float64 uav_stack_heading             # [rad] along the rows, oriented as the arena format's uav_stack.heading
string source_uav                     # name of the scanning UAV
