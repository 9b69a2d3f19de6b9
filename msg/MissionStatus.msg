# mission/status: the mission state machine of one UAV (issue 7; smach_ros's introspection is not
# available on this platform, so this small message of our own carries the active state path and
# the counters).
Header header
string uav_name
string state                  # active state path, e.g. 'S10_GRASPING/DESCEND_GPS'
float64 state_since           # [s] ROS time at which that state was entered
string item                   # plan item being handled ('c<channel>_l<layer>_s<slot>'), '' when none
uint32 grasps_tried           # S10 entries
uint32 grasped
uint32 placed                 # placements the mission confirmed (the brick stayed)
uint32 dropped                # bricks lost before their release (or let go after a placing failure)
uint32 bounced                # releases after which the brick was not on the wall
uint32 grasp_aborts           # magnet descents aborted (mass drop, attitude error, nothing gripped)
uint32 alignment_failures     # broken alignments during the GPS descent
uint32 abandoned              # bricks abandoned after two broken alignments (location banned)
string message                # last notable event
