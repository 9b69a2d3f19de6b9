# The mission state machines of one UAV (issue 7; paper Sec. 4.1, 6.4, 7.2, Fig. 6, 16, 19).
# Loaded by wall_building.mission.params.load_mission_params (every key validated, unknown keys
# refused).  Units: m, s, rad, kg.  Heights "GPS z" are body-origin heights in the GPS frame (above
# the ground); "BRICK z" are in the BRICK estimator's frame (the UAV's height above the tracked
# brick's centre, the detector's eq. 7 origin, src/vision/brick_relative_pose.cpp).

strategy:
  uav2_waits: false          # true: the paper's strategy (Sec. 4.1): UAV2 waits in S4 until UAV1 and
                             # UAV3 have landed or stopped responding; false (default, issue 7): all
                             # three build at once
  scanner: uav1              # the UAV that scans the arena (S5) and shares the map (Sec. 4.1)
  scan: true                 # false: no scanning flight; the map comes from the port (a given or
                             # saved map, e.g. a restart or a test with the ground-truth map)
  scan_attempts: 2           # [-] scanning flights before S5 gives up without a map: a refused map
                             # (a channel's walls not seen) flies the path again, back from its end,
                             # adding to the same detection map (~165 s each); chosen (full trial
                             # seed 1, session 11: the first of two identical runs got a map)
  max_items: 0               # [-] bricks of the plan handled (0 = all; >0 shortens a trial for tests)
  wait_start: true           # S1 waits for the start signal of the port (false: start at once)

timing:
  decision_period: 0.1       # [s] states decide at 10 Hz; chosen (detections at 20-30 Hz, paper
                             # Sec. 6.1: servoing needs a fresh estimate, not a decision each frame)
  takeoff_timeout: 30.0      # [s] S2: the UAV must be FLYING after this; chosen (take-off ~8 s)
  goto_speed_estimate: 2.0   # [m/s] used only for timeouts of transfer flights (timeout =
                             # distance / this + goto_margin); the medium constraints fly 2-3 m/s
  goto_margin: 20.0          # [s] chosen
  land_timeout: 120.0        # [s] S8 landing at home; chosen
  odom_timeout: 1.0          # [s] no odometry this long = lost estimator: hard failure (Sec. 4.1)
  map_timeout: 0.0           # [s] S3 waits this long for the map (0 = forever)
  map_grace: 10.0            # [s] S3 gives up this long after the scanning UAV landed or went silent
                             # without a map; chosen (> the relay's latched re-send period)

check:                       # S9 check UAV (Sec. 4.1: sensors connected, battery ready-to-fly)
  min_battery_voltage: 21.0  # [V] 6S pack, 3.5 V per cell; chosen (25.2 V full, sim battery model)
  stream_timeout: 1.0        # [s] a camera / depth / altimeter stream older than this is dead; chosen

safety:                      # hard failures: emergency landing where the UAV is (Sec. 4.1)
  hard_tilt_error: 0.6       # [rad] attitude control error beyond which the UAV elands; chosen
                             # (well above the 0.25 rad grasp abort)
  hard_tilt_time: 0.5        # [s] ... for this long: the jerk of a brick coming loose is no failure
                             # (seen in simulation: 0.62 rad for a moment); chosen

altitudes:
  search_height: 2.0         # [m] GPS z of the first alignment above the stack (the detector's
                             # "grasp approach at 2.0 m", issue 4); chosen
  place_height: 3.5          # [m] GPS z of the fixed altitude above the channel (Sec. 6.4/7.2:
                             # "flies to the fixed altitude above the mapped position"): the
                             # 1.7 m wall + 1.8 m so the whole 4 m channel fits the depth image
  wait_offset: 3.0           # [m] the wait position is this far beside the channel, toward the
                             # stack (Sec. 4.1 "designated wait position next to wall"); chosen
  arrive_tolerance: 0.3      # [m] a transfer flight has arrived within this; chosen

grasp:                       # S10, Fig. 16, Sec. 6.4
  align_tolerance: 0.2       # [m] first (GPS) alignment with the brick (Sec. 6.4)
  align_heading_tolerance: 0.2   # [rad] body x along the brick (the legs straddle it, uav_frames.yaml); chosen
  descend_height: 0.8        # [m] GPS z of the end of the GPS descent (Sec. 6.4)
  break_distance: 0.3        # [m] horizontal error that breaks the alignment during the descent; chosen
                             # (> the 0.2 m criterion so noise does not break it)
  lost_timeout: 1.0          # [s] no detection of the brick this long breaks the alignment; chosen
  max_alignment_failures: 2  # [-] broken alignments before the brick is abandoned and banned (Sec. 6.4)
  detection_timeout: 5.0     # [s] no brick of the wanted colour seen: the grasp fails (ban); chosen
  search_radius: 2.5         # [m] a detection counts when this close to the grasp position; chosen
                             # (a stack part is 8/3 m long, Sec. 4.2)
  no_target_wait: 5.0        # [s] no grasp position for the colour (every candidate next to a landed
                             # UAV, team rule 8): the UAV hovers this long, and the brick counts a
                             # failure (abandoned after planning.max_attempts); full trial seed 1,
                             # session 14: uav3 retried 211 times in a tight loop after uav1
                             # emergency-landed in the stack; chosen
  brick_align_tolerance: 0.03   # [m] second (BRICK) alignment, initial criterion (Sec. 6.4)
  brick_align_relax: 0.01    # [m/s] the criterion grows with time (Sec. 6.4 "relaxes with time"); chosen
  brick_align_max: 0.10      # [m] ... up to this; chosen (half the 0.20 m brick width)
  brick_align_timeout: 20.0  # [s] chosen
  touch_height: 0.43         # [m] BRICK z where the magnet face meets the plate: 0.10 (half the
                             # 0.20 m brick) + 0.006 (plate) + 0.32 (gripper face, uav_frames.yaml)
  descend_overshoot: 0.12    # [m] the descent reference goes this far below the touch height (the
                             # 0.05 m spring is compressed before the legs reach the ground); chosen
  descend_speed: 0.25        # [m/s] (Sec. 8.5); flown with the 'slow' constraint set
  grasp_constraints: slow    # control.yaml set for grasping and placing (0.25 m/s descent)
  transfer_constraints: medium   # control.yaml set for transfer flights
  mass_drop_factor: 0.75     # [-] estimated mass below this x nominal without the Hall sensors:
                             # the weight rests on the brick, the magnet did not attach (Sec. 6.3); chosen
  grasp_tilt_abort: 0.25     # [rad] attitude error growth during the descent: landing gear on the
                             # ground (Sec. 6.3); chosen
  bottom_timeout: 2.0        # [s] at the bottom of the descent without a grasp: abort; chosen
  max_grasp_attempts: 3      # [-] magnet descents per brick before the grasp fails (Sec. 6.3 "aborted
                             # and repeated"); chosen
  ascend_height: 1.5         # [m] BRICK z of the ascent after a grasp or an abort; chosen
  hall_confirm_time: 0.3     # [s] the Hall sensors must hold this long; chosen
  axis_gate: 0.35            # [rad] a brick heading more than this (mod pi) off the axis seen at the
                             # search height is a wrong-axis detection: below ~0.8 m the real
                             # detector's plate heading flips by pi/2 (ROS trial seed 31: 0.26 ->
                             # 1.83 rad), and the BRICK frame (eq. 6) with it; chosen: > the 0.2 rad
                             # align_heading_tolerance + 3 x the 0.05 rad detector accuracy
  gps_min_height: 0.5        # [m] lowest GPS z the controller accepts (config/control.yaml
                             # min_height): the floor of a magnet descent in the GPS frame (the magnet
                             # face is then 0.026 m into the 0.05 m spring on a brick's plate)
  descend_break_distance: 0.15  # [m] horizontal distance from the brick origin during the magnet
                             # descent that aborts it (the legs straddle a 0.20 m brick with 0.15 m
                             # each side, uav_frames.yaml); chosen
  abort_hall_grace: 0.2      # [s] a magnet-descent abort (other than the attitude one) waits this
                             # long for the Hall sensors before the magnet is switched off: the
                             # gripper state comes at 20 Hz (config/sim.yaml) and the decisions at
                             # 10 Hz, and the plate is hidden at the instant it engages (ROS trial
                             # seed 31: 2 of 12 just-attached bricks let go); chosen: 2 decisions
  brick_estimator: true      # false: the GPS-only ablation (issue 7 acceptance; paper Sec. 1/6:
                             # "relying on a traditional GPS ... making a precise grasping manoeuvre
                             # an unfavorable probabilistic event"): the BRICK estimator (visual
                             # servoing, Sec. 6.2) is never switched on, the whole grasp is flown in
                             # the GPS frame on the detected brick position (the detections still
                             # guide it), with the GPS frame's 0.5 m floor (gps_min_height);
                             # run_trial --gps-only

place:                       # S12, Fig. 19, Sec. 7.2
  align_tolerance: 0.10      # [m] horizontal alignment with the place spot; chosen (the channel
                             # mouth is 0.39 m for a 0.20 m brick, arena constants)
  spot_gate: 3.0              # [m] a place detection farther than this along the channel from the
                             # planned place (beyond [-gate, length + gate]) is ignored: the map is in
                             # the GPS frame of the scan, and the GPS error changes by up to ~2 m over
                             # minutes (sim GPS model: 0.7 m Gauss-Markov, control.yaml); chosen
  spot_body_gate: 0.15       # [m] a complete place spot counts along the channel in ALIGN (not DESCEND, not the
                             # release check) only with the body within this across the spot's axis: seen from
                             # farther aside the row and the carried brick shadow the cross-sections the channel's
                             # start and the row's end are found from.  Full ROS trial seed 4 (session 13,
                             # replay_place_view.py): uav3 0.28 m aside over channel 2 saw complete spots 0.29 m
                             # too far along, ALIGN settled on them, a RED and 3 bricks after it left their
                             # slots; 0.15 fixes that (test_complete_spots_seen_from_aside_...).  Placing bench
                             # (plant), seeds 21-50, gate 10 m / 0.15 m: 26/30 stayed both, along median
                             # -0.006 / +0.008 m (session 13's -0.021 / -0.050 over seeds 11-20 was the draw:
                             # half the first bricks there slide against the channel's end, -0.050 either way)
  spot_lateral_gate: 2.5     # [m] ... or farther than this from the mapped channel line (the parallel
                             # channel 0 / 2 of the W is > 5 m away; the perpendicular ones are
                             # rejected by their heading); chosen
  turn_after: 10             # [-] place detections in a row measured from the channel's end (heading
                             # reversed): the UAV turns by pi so the detector's left is the channel's
                             # start (docs/mission.md "Place detections"); chosen
  spot_timeout: 10.0         # [s] no complete spot this long: back over the mapped place and align
                             # again; chosen: after the search (search_steps x search_dwell = 8 s)
  spot_retries: 1            # [-] such re-alignments before the placing fails (DISCARD: the brick is
                             # let go beside the wall, reported to be planned again): a brick is never
                             # released over the channel without a confirmed spot (docs/mission.md
                             # "No blind release"); chosen
  align_timeout: 45.0        # [s] the search across (4 view points) and, after the re-alignment, along
                             # (session 12: 24 s for the across one in the full trial seed 2); chosen
  release_gap: 0.72          # [m] brick bottom above the layer surface at release: the body 1.246 m
                             # above it, just above spot_min_height (1.2 m + 0.046 for the ~0.02 m
                             # height noise), so the UAV follows the place spot down to the release:
                             # below that height the carried brick hides the wall from the depth
                             # camera and the ~0.06 m/s GPS-frame drift of the last 0.4 m (~1.5 s)
                             # moved the release 0.08 m across (mission plant, 20 seeds: 6/20 stayed
                             # with a 0.25 m gap, 14/20 with 0.674 m; paper Sec. 8.3: "dropping the
                             # brick from a higher height without any physical interaction with the
                             # wall").  The price is the impact speed (3.8 m/s), which the sim's
                             # bounce model charges (config/environment.yaml bricks)
  carried_drop: 0.526        # [m] body origin above the carried brick's bottom: 0.32 (gripper face)
                             # + 0.006 (plate) + 0.20 (brick height)
  release_tolerance: 0.04    # [m] along-channel error to the spot at the release height; chosen
  release_lateral_tolerance: 0.04  # [m] across the channel, in the GPS frame: the 0.20 m brick on
                             # the 0.24 m channel floor has 0.02 m each side before a corner overhangs
                             # (arena constants; the sim's bounce model), but the goal is the last spot
                             # seen above spot_min_height and the GPS frame moves ~0.06 m/s: a tighter
                             # GPS-frame tolerance only makes the UAV wait while it drifts; chosen
  release_settle_timeout: 1.5  # [s] not within release_tolerance after this: released anyway (or aligned
                             # again, max_realigns); with the placing frame (FrameWatch) waiting no
                             # longer lets the GPS frame carry the UAV off: bench_placing.py --seeds 20
                             # (occlusion 0.2), seeds 11-30 / 31-50: 0.5 s 16/20, 13/20 stayed; 1.0 s
                             # -, 14/20; 1.5 s 17/20, 16/20 (lateral max 0.082 / 0.066 m); chosen
  lateral_gate: 0.1          # [m] DESCEND: a complete place spot this close to the spot across the channel
                             # corrects the lateral goal (ROS place frames jitter +-0.05 m across); chosen:
                             # < half the 0.24 m floor
  lateral_from_incomplete: true  # true: incomplete spots correct it too, while the carried brick is at most
                             # spot_lateral_max_length long.  Session 6 (full ROS trial seed 31, spots
                             # against the truth): complete spots' lateral median -0.026 / -0.009 / +0.004 m,
                             # incomplete -0.073 / -0.062 / -0.012 m (8 of the 10 bounces to that side):
                             # false.  Session 12, full trial seed 1 with session 10's detector
                             # (scripts/analysis/trial_spot_error.py [--incomplete], body 1.15-1.55 m above
                             # the layer): incomplete RED -0.011 / +0.001 / -0.012 / -0.007 m median (p10
                             # -0.05, p90 +0.03..+0.04), GREEN -0.001 / -0.008 / -0.010; complete RED
                             # -0.022 / -0.012 / -0.009 / -0.011; BLUE incomplete -0.067 / -0.088 at
                             # 1.25-1.45 m (n 12 / 15): not used.  Over the spot the carried brick hides
                             # the row's end and only incomplete spots came for the last 3 s (uav2 at
                             # 907-910 s: the placing frame drifted 0.06 m across meanwhile, the brick
                             # bounced 0.064 m across).  bench_placing.py --seeds 20, seeds 11-30 / 31-50
                             # stayed: false 19 / 11, true 18 / 17 (|lateral| median 0.028 / 0.051 ->
                             # 0.025 / 0.019 m)
  descend_along: true        # DESCEND also corrects the spot along the channel, from complete spots within
                             # align_spread of the mean (seen above spot_min_height): the placing frame's
                             # own drift (the optic flow's velocity bias, control.yaml: 0.01-0.02 m/s in the
                             # ROS trials) moves the spot 0.03-0.07 m between ALIGN and the release (plant
                             # seed 11: 0.214 -> 0.268 m in 2.4 s)
  max_realigns: 1            # [-] more than 2 x release_lateral_tolerance across the channel at the
                             # settle timeout (the brick would bounce off; or release_along_realign along
                             # it, below): climb back and align again
                             # this many times per placing, then release anyway; chosen
                             # short: the goal is the last spot seen above spot_min_height, and the
                             # GPS frame moves ~0.06 m/s (docs/mission.md "The release check"), so
                             # waiting longer for a GPS-frame precision only adds drift
  release_along_realign: 0.08  # [m] ... or more than this along it (2 x release_tolerance): full trial seed 31
                             # (session 8), released 0.10 m off "anyway", a RED brick landed 0.17 m before
                             # its slot, on its neighbour, fell, and the check took it for placed
  release_wait: 0.5          # [s] after the magnet is off; chosen (short: the check compares
                             # detections in the GPS frame, which drifts ~0.06 m/s in the sim)
  align_above_layer: 1.5     # [m] body above the layer surface while aligning with the spot (at most
                             # altitudes.place_height): the place detector's spots have a median error
                             # <= 0.05 m there, 0.10 m at 1.8 m (stereo noise; gtest PlacePipeline.
                             # SpotsDuringTheDescentDownToTheMinimumHeight); the channel's start need
                             # not be in view (a spot is complete next to the brick row's end)
  view_row_end: 0.4          # [m] ALIGN hovers with the spot's left neighbour's end (or the channel's
                             # start) this far ahead of the body, in the direction it faces: with a
                             # brick carried the wall under the body is unseen (the carried brick's and
                             # the leg's shadows).  Measured: ROS trial seed 31 (sessions 5-6) complete
                             # spots with the row's end 0.2-0.36 m ahead of the body, none right above
                             # the spot (6 ALIGN timeouts); bench_detect.py --only place --list-fp
                             # (session 6, rendered, level): complete RED / GREEN spots with it 0.4-0.55
                             # m ahead, none at 0.25-0.35 m with two or three bricks (session 7, the
                             # D435's wide axis along the channel: complete with the body 0.45-0.9 m
                             # behind a RED spot, 0.6-0.9 m behind a GREEN one); the view reaches 1.29 m
                             # ahead at align_above_layer (0.23 + check_view_tan_forward x 1.42 m);
                             # chosen (ALIGN searches around it)
  axis_gain: 0.3             # [-] ALIGN: low-pass gain of the channel axis's offset across the channel,
                             # from every place detection (complete or not: place_rules.AxisWatch); the
                             # search's view points lie on it.  The D435's 58 deg axis across the channel
                             # sees +-0.7 m at the alignment height and the map's GPS frame has moved up to
                             # ~1 m since the scan: on the mapped line the wall lay at the image's edge and
                             # no spot was complete (ROS trial seed 31, session 7, 0.4 m off); chosen
  axis_step: 0.05            # [m] ... the search view point follows it when it moves this much; chosen
  incomplete_behind: 0.3     # [m] ALIGN flies to an incomplete spot (the free wall's left end not in view)
                             # only when it lies this far behind the body: it is then the leftmost visible
                             # wall point (Sec. 7.1: move left).  Nearer ones are the unseen bins under
                             # the carried brick taken as free (ROS trial seed 31, session 6: incomplete
                             # spots within 0.15 m of the body led the UAV back past the channel's start);
                             # chosen
  search_dwell: 2.0          # [s] ALIGN without a complete place spot this long: the view point moves
                             # search_step along the channel, alternately on and back (first back when
                             # incomplete spots came: the free wall's left end is not in view; else on:
                             # no free wall in view, the row ends beyond the view).  The mapped place is
                             # in the scan's GPS frame, which moves up to ~1 m; the view reaches 1.29 m
                             # ahead of the body; chosen
  search_step: 0.4           # [m] the complete spots span ~0.45 m of view points (bench_detect, above); chosen
  search_steps: 4            # [-] +-0.8 m; then, at spot_timeout (8 s) without a complete spot, back to
                             # the mapped place (spot_retries); chosen
  align_window: 2.0          # [s] ALIGN's spot is the median of the complete spots of this long
                             # (one in five ROS spots was 0.2-0.7 m too far: the start misread);
                             # short: the GPS frame moves ~0.06 m/s; chosen
  align_min_spots: 3         # [-] ... of at least this many within align_spread of the median; chosen
  align_spread: 0.10         # [m] chosen: twice the detector's median spot error (0.053 m, bench_detect)
  release_settle_radius: 0.15  # [m] DESCEND's release_settle_timeout runs only within this of the
                             # spot horizontally (the descent from the view point is mostly a flight
                             # along the channel); chosen
  release_speed: 0.05        # [m/s] DESCEND releases (and runs release_settle_timeout) only below this
                             # horizontal speed: the brick leaves with the UAV's velocity (ROS trial seed
                             # 31, session 6: bricks landed 0.08-0.14 m past their spots after the flight
                             # from the view point).  bench_placing.py --seeds 20, seeds 11-30 / 31-50:
                             # 0.1 m/s along error median +0.019 / +0.035 m, stayed 17 / 17; 0.05 m/s
                             # -0.007 / -0.019 m, stayed 19 / 15; chosen
  frame_smoothing: 0.0       # [s] time constant of a low-pass on the GPS frame's measured motion
                             # (place_rules.FrameWatch; 0 = off): the GPS estimate's noise moves it
                             # 0.02-0.05 m within 0.1-0.2 s, and the goal follows (plant seed 15: the UAV
                             # never settled within 0.04 m).  bench_placing.py --seeds 20, seeds 11-30 +
                             # 31-50 stayed: 0 s 17 + 17, 0.3 s 13 + 18, 1.0 s 16 + 17 of 40 (session 6):
                             # no gain beyond the noise, so off
  blind_estimator: GPS       # DESCEND below spot_min_height (no spots: flown on the last one) and the
                             # release in this estimator: GPS, or OPTFLOW (paper Sec. 3.2's backup
                             # estimator, the placing frame shifted by the offset FrameWatch measured: the
                             # GPS estimate's wander, 0.1-0.2 m within 3 s, no longer moves the UAV; back to
                             # GPS after the release).  ROS trials (session 7, one UAV, 400 s, hold_margin
                             # 0.05) seeds 31 / 32 / 33: GPS 5 / 4 / 5 correct, 2 / 1 / 0 bounced; OPTFLOW
                             # 3 / 3 / 3 correct, 2 / 3 / 2 bounced (bench_placing.py --seeds 40: OPTFLOW
                             # 34 stayed, GPS 32-33): GPS
  hold_margin: 0.05          # [m] DESCEND first flies along the channel onto the spot this far above
                             # spot_min_height (the spots still seen), then straight down to the release
                             # height (blind_estimator): descending while flying along, half the flight was
                             # blind, ~3 s on the optic flow's drift (0.02-0.025 m/s: 0.09 m) and the brick
                             # landed 0.18 m past its spot (ROS trial seed 31, session 7, one UAV); chosen
  over_radius: 0.06          # [m] ... onto the spot: within this of it horizontally; chosen
  aim_brick: true            # DESCEND aims the carried brick's centre at the spot, not the body: the
                             # magnet takes the brick where the UAV met the plate (the BRICK estimate
                             # then: up to 0.07 m off the centre in the plant, 0.006-0.062 m in the ROS
                             # trial seed 31), and the body-aimed brick landed that far across
  spot_min_height: 1.35      # [m] body above the layer surface below which place detections are not
                             # used (DESCEND holds its goal, CHECK climbs to it): the carried brick
                             # hides the wall from the camera lower down (gtest PlacePipeline.
                             # SpotsDuringTheDescentDownToTheMinimumHeight: spots 0.2-0.6 m off at 0.9 m).
                             # ROS trials seed 31: at 1.16-1.24 m complete spots lay 0.0-0.4 m too far
                             # along (session 6: the mean crept, the brick 0.12 m past its slot) and
                             # 0.04-0.09 m to the camera's side across (session 7, one UAV: the body
                             # dragged 0.09 m off while settling, bounced); with 1.2: RED rows at +0.10,
                             # +0.15 m; ALIGN is at 1.5 (align_above_layer), the release at 1.25
  spot_lateral_min_height: 1.2  # [m] ... but DESCEND keeps correcting the lateral goal (not the along one)
                             # from complete spots down to this height, under the 1.246 m release
                             # height: the GPS frame wanders ~0.1 m within 3 s (control.yaml gps) and
                             # the UAV spends 1.5-3.5 s settling below spot_min_height.  1-UAV ROS trial
                             # seed 31 (session 9, scripts/analysis/trial_spot_error.py): complete spots'
                             # lateral error against the truth carrying RED, body 1.15-1.25 m above the
                             # layer: median +0.001 m, p10/p90 -0.043/+0.041 (n 66; 1.35-1.45 m: -0.002,
                             # -0.028/+0.028);
                             # the bricks were let go 0.06-0.09 m across while the last spots used lay
                             # within 0.03 m; gtest PlacePipeline.SpotsDuringTheDescentDownToTheMinimumHeight
                             # (1.2 m: across median < 0.05)
  spot_lateral_max_length: 0.6  # [m] ... only while carrying a brick this long or shorter (RED, GREEN).
                             # Session 9 had 0.3 (RED only): full ROS trial seed 33, complete spots' lateral
                             # error against the truth by the carried length, body 1.15-1.35 m above the
                             # layer: RED median +0.009 / -0.009 m, GREEN -0.073 / -0.068 (84 % / 70 % beyond
                             # 0.06 m), BLUE -0.015 / -0.025.  The place detector's one-sided erosion and the
                             # carried brick's shadow on the far edge caused most of it (docs/detectors.md
                             # "The channel's mid-line", session 10; gtest PlacePipeline.SpotsUnbiasedWhatever
                             # TheCarriedBrick: GREEN at 1.15 m -0.052 -> -0.003 m).  Session 10, the same
                             # trial with that detector and 1.2 (scripts/analysis/trial_spot_error.py): RED
                             # 1.15-1.25 / 1.25-1.35 m -0.001 / -0.007 (0 % beyond 0.06), GREEN -0.060 (n 13)
                             # / +0.006 (n 22), BLUE -0.060 / -0.028 (50 % / 11 % beyond 0.06): 2 of 4 BLUE
                             # released bounced, -0.073 / -0.083 m across, 0 of 9 GREEN
  check_timeout: 3.0         # [s] complete place detections at the check height; chosen
  check_frames: 5            # [-] complete place detections voting on "the brick stayed"; chosen
  stay_margin: 0.0           # [m] the brick stayed when the free wall begins more than this ahead of
                             # where it was let go along the channel (L/2 ahead after a good
                             # placement, L/2 behind after a bounce: the middle); chosen
  check_min_bounced: 3       # [-] votes a 'bounced' verdict needs (fewer: unconfirmed, taken as placed, unless 2 lie
                             # a quarter of the brick's length behind: place_rules.check_verdict): ROS
                             # trial seed 31 (session 6, one UAV): one vote of -0.32 m judged a brick that
                             # stayed bounced, and the same slot's next brick found no spot; chosen
  check_dead_zone: 0.02      # [m] a median vote within this of stay_margin is "unconfirmed" (taken as
                             # placed).  Both wrong verdicts shift the rest of the row by one slot (a
                             # bounce taken as placed: the next brick fills the gap; a stay taken as
                             # bounced: the same colour again after it), so the nearer side wins.
                             # Was 0.08 while the votes were in the drifting GPS frame (session 6: a
                             # stay judged bounced at -0.05 m); they are in the placing frame since
                             # session 7.  Full trial seed 31 (session 8): a bounced RED at a median
                             # -0.07 m was taken as placed and 4 bricks of its row went one slot off
  # The release check's viewpoint and height (placing.check_viewpoint / check_height,
  # docs/mission.md "The release check"): check_back behind the brick's near end along the
  # channel, at the alignment height or, for a longer brick, high enough that the depth camera's
  # view along the channel holds the neighbour's end (check_view_behind before the slot) and a RED
  # spot after the brick (check_view_ahead), at most altitudes.place_height
  check_back: 0.40           # [m] the front leg's shadow (from beside the camera toward the body's
                             # centre, uav_frames.yaml landing_gear, cameras.yaml uav_model) hides the
                             # wall from ~1 m behind the camera to ~0.03 m behind it (1.5 m above the
                             # layer): the neighbour's end, 0.05 m before the slot, must lie ahead of
                             # the camera (0.23 m ahead of the body) to be seen when the brick bounced.
                             # Full ROS trial seed 3 replayed (scripts/analysis/replay_place_view.py
                             # TRIAL uav3 652 --channel 2 --at ALONG -0.07 1.47): the neighbour's end
                             # 0.17 m behind the camera -> incomplete spots only (a bounced GREEN taken
                             # as placed); 0.06 m and more ahead -> complete.  0.40 leaves 0.12 m for
                             # the placing frame's error (0.2 m there); was 0.25 (-0.03 m: the edge)
  check_view_ahead: 0.35     # [m] a RED spot after the brick's far end: 0.05 gap + 0.30 brick
  check_view_behind: 0.10    # [m] the neighbour's end before the slot: 0.05 gap + 0.05
  check_view_tan_forward: 0.744   # [-] the D435 depth view along its image x axis (87 deg, paper Sec. 2),
                             # which the mount (uav_frames.yaml rgbd) puts along body x, tilted 7.1 deg
                             # back toward the body: x / -z of the image edge's ray forward of the camera ...
  check_view_tan_backward: 1.226  # [-] ... and backward (computed from the mount's rpy and cameras.yaml
                             # depth FOV: test_mission_placing checks)
  check_camera_offset: 0.23  # [m] the depth camera forward of the body origin (uav_frames.yaml rgbd)
  check_camera_below: 0.08   # [m] ... and below it (uav_frames.yaml rgbd)
  spot_gap: 0.05             # [m] the place spot's gap after its left neighbour: must equal
                             # detection.yaml place.end_gap (test_mission_placing checks)
  aim_gap: 0.04              # [m] the gap after the left neighbour that ALIGN and DESCEND aim the brick at
                             # (the spot moved back by spot_gap - aim_gap; the release check keeps spot_gap).
                             # Each brick's place is measured from its neighbour, so errors add up along a
                             # row: full trial seed 31 (session 8), 14 bricks let go +0.02 m (mean; -0.08 ..
                             # +0.13) from their neighbour's end + spot_gap, rows crept 0.2 m and the last
                             # slots had no room (6 discards).  The sim lands a brick that overlaps its
                             # neighbour against it (sim/bricks.py).  Was 0.02 until session 13: the gaps
                             # between neighbours in the full trials (wall_bricks.yaml) then had a median of
                             # 0.012 m (seed 3, 18 gaps, 8 of them abutting) and 0.045 m (seed 2, 12 gaps)
                             # against the pattern's 0.05: seed 3's rows crept back 0.03 m per brick and 4
                             # bricks left their slot's tolerance (0.15 m).  0.04: the mean of both biases

team:                        # sharing the arena (mission/coordination.py, docs/mission.md "Sharing the arena")
  lock_radius: 3.0           # [m] R: horizontal radius of a UAV's claimed column and of the area
                             # lock; chosen: > 2 x the 0.52 m rotor disc radius (environment.yaml
                             # events.collision_radius) + ~2 m relative GPS drift of two UAVs
                             # (0.7 m Gauss-Markov per axis each, control.yaml)
  lock_timeout: 60.0         # [s] waiting longer (area lock, a held transfer) fails the grasp /
                             # placing attempt softly; chosen
  place_lock_timeout: 180.0  # [s] the area lock of a placing: failing it lets the held brick go beside the
                             # wall (DISCARD), which costs the brick and often the slot (its colour's
                             # candidates run out: full trial seed 31, session 8, uav1 discarded its BLUE
                             # brick after 60 s while uav2 and uav3 held for each other's climbs, and its
                             # slot was abandoned); as hold_timeout
  layer_margin: 0.25         # [m] m: a UAV more than this off its transit altitude is off its layer
                             # (climbing, descending, working); chosen: > the ~0.1 m hover error,
                             # < the 0.5 m between place_height (3.5) and the 3 / 4 m layers
  vertical_clearance: 1.0    # [m] c: two UAVs closer than lock_radius horizontally stay at least
                             # this apart vertically: the 1 m between the transit layers (Sec. 4.2,
                             # planning.yaml altitudes); the sim collides below 0.3 m
                             # (environment.yaml events.collision_height), the rest is overshoot
  hold_margin: 1.0           # [m] H: a level leg holds this far outside a claimed column: one relay
                             # + one decision period (~0.2 s) at the 2-3 m/s transfer speed plus
                             # the ~0.5 m braking distance of the medium constraints; chosen
  lock_confirm: 1.0          # [s] an area lock is taken only after no peer blocked it this long:
                             # > 2 x the latency of a peer's state (relay heartbeat 10 Hz,
                             # relay.yaml, + one 0.1 s decision period), so two UAVs entering
                             # AREA_LOCK at once both see the other waiting (rule 6 b); chosen
  hold_timeout: 180.0        # [s] a transfer held by the rules longer than this fails (a grasp is
                             # retried, a held brick let go beside the wall): longer than
                             # lock_timeout, since the peers it waits for finish their attempt and
                             # leave (no cycle, coordination.py); only a stuck peer gets here; chosen
  yield_after: 5.0           # [s] a transfer's vertical leg held this long by a working peer whose claimed
                             # column it stands in backs away R + H from it at its altitude, then goes on
                             # (rule 4c): that peer's own descent may wait for this UAV.  Full trial seed 33
                             # (session 10): uav2, climbing to its layer 2.1 m from uav3's place, and uav3,
                             # descending onto it, held for each other 180 s; chosen: a few decision-relay
                             # periods over the lock_confirm (1 s) a peer needs to see the state
