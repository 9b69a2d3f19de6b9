# A line segment along one brick colour of the UAV stack (paper Sec. 5.5, Fig. 22b), world frame.
uint8 type                    # Detection.BRICK_* (= Body.TYPE_BRICK_*)
geometry_msgs/Point center    # [m] mean position of the colour's bricks (z = 0)
float64 heading               # [rad] median heading of all stack bricks (along the rows; mod pi)
float64 length                # [m] extent of the colour's brick centres along the heading
uint32 count                  # bricks of this colour used
