# One mapped UAV wall channel (paper Sec. 5.5), world frame.
uint8 index                   # 0..3 in W order (docs/arena_format.md: left to right seen from the W's front); 3 = ORANGE
geometry_msgs/Point center    # [m] centre of the segment; z = mean detected wall-top height
float64 heading               # [rad] along the W chain: the end of channel i meets the start of channel i+1
float64 length                # [m] from the intersections of the W's line approximations
