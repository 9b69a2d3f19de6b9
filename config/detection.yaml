# Detector thresholds (src/nodelets/detector_nodelet.cpp; loaded into its private namespace by
# launch/detectors.launch).  Field-tuned ones are also dynamic_reconfigure parameters
# (cfg/Detection.cfg), seeded from these values.  Units in brackets; sources in comments.
world_frame: world           # tf frame of the detections
ground_z: 0.0                # [m] world z of the arena ground (colour plane heights)
hsv:                         # paper Table 1 (OpenCV 8-bit HSV), [h_min, h_max, s_min, s_max, v_min, v_max]
  white: [0, 180, 0, 60, 180, 255]
  red1: [0, 8, 70, 255, 80, 255]
  red2: [160, 180, 70, 255, 80, 255]
  green: [44, 80, 60, 255, 60, 255]
  blue: [80, 130, 60, 255, 60, 255]
  orange: [9, 25, 150, 255, 80, 255]   # project choice: no Table 1 row (sim orange H 14, sand H 19 S 102)
ground:
  min_pixels: 1000           # [px] Sec. 5.2: "more than 1000 px have a larger or equal measurement"
  altimeter_above: 3.5       # [m] Sec. 5.2: above 3.5 m combine with the Garmin altimeter
  altimeter_weight: 0.5      # [-] project choice
wall:
  above_ground: 1.0          # [m] Sec. 5.2: "higher than 1 m above the ground"
  min_width: 0.25            # [m] Sec. 5.2: wall width 0.25-0.40 m
  max_width: 0.40            # [m]
  length_ratio: 0.8          # [-] Sec. 5.2 / Fig. 8: rectangle length < 0.8 x sum of both lines
  max_angle: 0.15            # [rad] thr_1 of Alg. 1 (project choice)
  min_height: 1.0            # [m] Sec. 5.4: wall segments outside [1.0, 2.3] m are excluded
  max_height: 2.3            # [m]
  min_line: 0.4              # [m] project choice
  open_px: 3                 # [px] opening of the reduced mask: isolated ground pixels that the 0.6 m RMS
                             #      noise at 4.5 m (Sec. 5.2) lifts above 1 m; walls are >= 5 px wide
  merge_gap: 1.0             # [m] collinear wall pieces this far apart are one wall (the own leg, dropouts)
depth_brick:
  above_ground: 0.15         # [m] Sec. 6.1: "threshold value of 0.15 m"
  size_tol: 0.06             # [m] project choice
  open_px: 3                 # [px] as wall.open_px (ground speckle above 0.15 m at 2 m)
plate:
  plate_height: 0.206        # [m] Sec. 5.3: brick height 0.2 m (+ 6 mm plate, MBZIRC rules)
  min_length: 0.12           # [m] minimal rectangle of a whole plate (plates 0.19-0.30 x 0.15 m)
  max_length: 0.38           # [m]
  min_width: 0.09            # [m]
  max_width: 0.21            # [m]
  u_max_height: 1.5          # [m] Alg. 2: U shapes "only for detection from distance less than 1.5 m"
  layer_check: true          # plates on taller stacks (UGV pillars 0.6-0.8 m, Sec. 5.2) at their layer,
                             # from the silhouette of the stack's side faces (src/vision/plate_layer.cpp)
  max_layers: 4              # [bricks] highest stack considered (0.8 m pillars)
  # The layer test (docs/detectors.md "Scan false positives"): the silhouette of a k-stack's side
  # faces towards the nadir, confirmed only by ground seen where a (k+1)-stack would hide it.
  layer_min_offset: 1.0      # [m] nearer the nadir a 0.2 m side face projects to < 0.05 m (< 2 px at
                             #     4.5 m): Alg. 2's plane (parallax < 0.17 m)
  layer_min_ground_px: 2     # [px] ground pixels in a band that end the stack (1: a blended edge pixel)
  layer_side_fraction: 0.8   # [-] the brick's colour in this share of a band: its side face (measured:
                             #     0.6-0.9 give the same bench figures; a neighbour's corner covers less)
  ground_min_s: 40           # [HSV S] ground is saturated: sand S 102 (cameras.yaml), grey structures < 30
  ground_min_v: 90           # [HSV V] and bright: sand ~200, the UAV's dark grey legs ~50 (their noise
                             #     reaches S 40-60 at that V)
fusion:
  match_distance: 0.25       # [m] project choice
track_gate: 0.5              # [m] the tracked brick may move this much between frames
roi_margin: 0.25             # [m] GRASP: colour searched this far beyond the tracked brick (project choice;
                             #     5x the 0.05 m a 1 m/s approach moves in one 20 Hz frame)
plate_ground_from_depth: true  # GRASP: the colour camera's plate plane on the depth camera's ground (Sec. 5.2:
                             #     "The LiDAR height measurement was not used during the grasping or placing
                             #     of a brick. Instead, we used a ground plane distance estimated from the
                             #     RealSense"); false: on ground_z in the altitude estimate's frame
depth_ground_tolerance: 0.12 # [m] a depth ground further than this from ground_z is not used (the altitude
                             #     estimate drifts ~0.05 m, control.yaml; brick tops are 0.2 m up)
depth_ground_max_height: 1.2 # [m] only with the depth camera this close to the ground: the D435's noise grows
                             #     with range squared (bench_detect --grasp-alts: the refined ground is ~4 cm
                             #     off at 2 m, < 3 mm below 0.8 m)
place:
  close_px: 5                # [px] Sec. 7.1: closing against the tiled top
  erode_px: 3                # [px] Sec. 7.1: erosion removes the acrylic wings
  wall_height: 1.7           # [m] channel floor (arena constants)
  range_bias: 0.05           # [m/m] the reduction's 8 x 8 minimum lifts a surface by about this per metre of
                             #     range (the stereo noise spreads more with range): the ground estimate, 1.7 m
                             #     farther than the wall's top, is lifted more, and the expected floor is
                             #     wall_height x (1 - range_bias) above it.  Measured on the rendered D435 noise
                             #     (cameras.yaml, datasheet): ground +0.13 m at 3.2 m, the wall's top +0.045 m at
                             #     1.5 m (gtest NoSpotBeforeARowThatRunsBeyondTheView, docs/detectors.md)
  end_gap: 0.05              # [m] arena slot layout: gap at the channel end and between bricks
  mask_range: 0.8            # [m] Sec. 7.1 automatic mask: depth nearer than this after the grasp
  mask_frames: 5             # [-]
  mask_tolerance: 0.1        # [m] a masked pixel is dropped only while its depth is within this beyond
                             # the attached object's (the brick let go uncovers the placed brick: the
                             # release check, docs/detectors.md); chosen: the carried brick's top is
                             # ~0.25 m from the camera, the placed one >= 0.5 m at the release height
  wall_width: 0.30           # [m] wall block top width (arena constants WALL_BLOCK_WIDTH): the channel strip
  floor_width: 0.24          # [m] channel floor width (arena constants CHANNEL_FLOOR_WIDTH): its middle holds
                             #     the layer's surface heights
  brick_width: 0.20          # [m] brick width (arena constants BRICK_WIDTH, MBZIRC rules): the channel's
                             #     cross-section over a row of placed bricks is their top (the lips beside
                             #     them hide behind the bricks from the camera beside the body)
  search_angle: 0.35         # [rad] strip axis searched this far around the previous frame's direction (no
                             #     mapped heading); the W's neighbours meet at 90 +- 15 deg (arena constants W_ANGLE_TOL)
  mapped_search_angle: 0.005 # [rad] ... around the mapped channel direction of the request (the refined axis
                             #     stays within it too): the map's heading is the better one.  Mapped heading
                             #     error <= 0.03 rad (issue 5 target; full trial seed 2: 0.006-0.013) + GPS
                             #     heading drift 0.01 (control.yaml), while the strip's own axis over the 1-2 m
                             #     in view, one end under the carried brick's shadow, tilted 0.05-0.09 rad
                             #     (replays of seed 2 at 1.5 m over channel 0, layer 1 and 2: the spot's
                             #     across error median -0.02..-0.07 m with 0.1, -0.00..-0.03 m with 0.005;
                             #     scripts/analysis/replay_place_view.py, docs/detectors.md "The channel's
                             #     axis").  0.1 before; the ROS trial's place detections 1.2-1.5 m above the
                             #     wall jittered +-0.2 rad with 0.35
  min_bin_px: 2              # [px] central pixels a 0.05 m bin needs to be seen free/occupied (measured: 4-12
                             #     px per bin at 1.6 m, docs/detectors.md)
  strict_unseen: false       # [-] true: masked/invalid depth hides the channel's start end and ends a free
                             #     stretch (right in principle); false: the paper's fixed-mask semantics, unseen
                             #     bins count as free unless the memory saw a brick there.  Measured (ROS trial
                             #     seed 31, one UAV, 400 s): true -> no complete spot over the slot, 0 placed
                             #     (ALIGN timeouts); false -> 3 correct, 0 bounced (session-4 code: 2 correct,
                             #     3 bounced); docs/detectors.md "Unseen stretches"
  open_end: 0.25             # [m] a free stretch after the row's end that runs to the image border (the wall
                             #     continues beyond the view) and is at least this long gives the spot, the rest
                             #     beyond the view taken as free: the channel is filled from its start end.  The
                             #     D435's view along the channel (until session 7 its 58 deg axis, uav_frames.yaml)
                             #     reached 0.81 m ahead of the body at the alignment height and the carried
                             #     brick's shadow hides ~0.2 m: a GREEN (0.65 m with the gap) or BLUE spot never
                             #     fit (full trial seed 31: rows stopped at their first GREEN slot); with the
                             #     87 deg axis along the channel the view reaches 1.29 m ahead.  Chosen: a
                             #     RED brick's near part; 0 = off
  after_last_run: true       # [-] true: the spot is after the last brick run in view (a free stretch before it,
                             #     the gap of an abandoned slot, is passed; the mission skips abandoned slots,
                             #     PlanState.skipped_before); false: the paper's leftmost free spot (Sec. 7.1).
                             #     Full ROS trial seed 3 (session 12, leftmost): uav1 saw the spot after the RED
                             #     placed beyond channel 0's abandoned BLUE slot as often as the gap, and a RED
                             #     aimed past the gap from it landed 1.4 m off; the release check could not
                             #     judge any brick after a gap (the gap came first); docs/detectors.md
  memory: 4.0                # [s] a stretch of the channel unseen now (the leg's and the carried brick's
                             #     shadow lie right under the UAV, over the spot) takes the state an earlier
                             #     frame of the request saw there, at most this old; an unseen stretch never
                             #     counts as free otherwise (ROS trial seed 31: a leg hid a placed brick and the
                             #     spot went onto it).  Chosen: the ~2 s descent from the alignment height
                             #     with margin; the GPS frame moves ~0.1 m in 4 s (control.yaml drift)
  min_brick_bins: 3          # [bins] occupied 0.05 m bins in a row that make a brick: half the shortest (0.3 m)
                             #     brick; shorter runs are the 8 x 8 minimum of the stereo noise (measured)
  level_tolerance: 0.05      # [m] a wall pixel is a top of its level only this close to the level's plane;
                             #     between two levels it sees a face (a row's end face, seen from the camera
                             #     ahead, projected onto the level above lay beyond the row's end).  Measured
                             #     (gtest PlacePipeline.SpotsUnbiasedWhateverTheCarriedBrick, D435 noise, body
                             #     1.35-1.45 m above the layer): complete spots' along median +0.034..+0.097 m
                             #     with no limit (and the end from the farthest pixel), +0.019..+0.042 with
                             #     0.05 and the lanes' median; 0.04: fewer complete spots.  0.1 = off
