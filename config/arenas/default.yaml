# Default MBZIRC 2020 Challenge 2 arena (hand-written), roughly the competition layout
# (paper Fig. 7a): a 40 x 50 m net, the take-off area along the south border, the UAV brick
# stack and the UGV area in the middle, the UAV 'W' wall in the north with its front facing
# south (toward the take-off area).  Format: docs/arena_format.md.
# Check with: nodes/arena_tool check config/arenas/default.yaml
name: default
notes: hand-written default layout; W centre (20, 38), axis +x, front -y
frame: world                 # x east, y north [m]; headings [rad] counter-clockwise from +x
border: [[0.0, 0.0], [40.0, 0.0], [40.0, 50.0], [0.0, 50.0]]
takeoff_area: {center: [20.0, 4.0], heading: 0.0, size: [20.0, 5.0]}
uav_start:                   # UAV1, UAV2, UAV3: [x, y, heading]
  - [14.0, 4.0, 1.570796]
  - [20.0, 4.0, 1.570796]
  - [26.0, 4.0, 1.570796]
uav_wall:                    # W order (left to right seen from the front = south); 3 = ORANGE
  - {center: [15.7574, 38.0], heading: -0.785398}
  - {center: [18.5858, 38.0], heading: 0.785398}
  - {center: [21.4142, 38.0], heading: -0.785398}
  - {center: [24.2426, 38.0], heading: 0.785398}
ugv_wall:                    # an 'L' of two segments
  - {center: [31.0, 32.0], heading: 0.0, length: 6.0}
  - {center: [34.0, 30.0], heading: 1.570796, length: 4.0}
uav_stack: {center: [12.0, 22.0], heading: 0.0}       # 8 m side along x, rows stacked along +y
ugv_stack: {center: [30.0, 22.0], heading: 1.570796}  # 5 m side along y
pattern:                     # per layer, per channel: colours from the channel's start end
  layer1: [RRGBRGR, GRRBRRG, RGRRBGR, OO]
  layer2: [GRRRBGR, RRGRGBR, BRRGRRG, OO]
