# One body in /sim/world_state.  Types are defined here once for the whole project.
uint8 TYPE_UAV=0
uint8 TYPE_BRICK_RED=1
uint8 TYPE_BRICK_GREEN=2
uint8 TYPE_BRICK_BLUE=3
uint8 TYPE_BRICK_ORANGE=4
uint8 TYPE_UAV_WALL=10
uint8 TYPE_UAV_WALL_WING=11
uint8 TYPE_UGV_WALL=12
uint8 TYPE_TAKEOFF_AREA=13
uint8 TYPE_BORDER=14
uint8 STATE_STATIC=0
uint8 STATE_RESTING=1
uint8 STATE_FALLING=2
uint8 STATE_ATTACHED=3
uint8 STATE_FLYING=4
uint8 STATE_CRASHED=5
string name
uint8 type
uint8 state
geometry_msgs/Pose pose     # centre of the box, world frame
geometry_msgs/Vector3 size  # box extents along its x (length), y (width), z (height) [m]
string attached_to          # UAV name when state == STATE_ATTACHED
