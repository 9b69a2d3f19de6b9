# Detection map and topological mapper (src/wall_building/mapping, nodes detection_map and
# topological_mapper).  Paper: /work/shared/reference/wall_building_paper.txt.  Every value has
# its unit and its source: "Sec. x.y" = stated in the paper, "project" = our choice (with why).
# Units and ranges are checked by mapping/params.py; every key is required.

detection_map:             # bank of LKFs, one per object hypothesis (Sec. 5.4)
  # --- preconditions before fusing (Sec. 5.4) ---
  other_target_radius: 5.0       # [m] drop objects this close to another UAV's current target (Sec. 5.4)
  other_target_timeout: 5.0      # [s] another UAV's target not refreshed for this long is forgotten (project)
  border_margin: 0.0             # [m] objects must lie this far inside the arena border (Sec. 5.4: "outside of the designated challenge area")
  ban_radius: 0.5                # [m] bricks this close to a failed grasp are dropped (Sec. 5.4); project: < 0.67 m row spacing + drift
  wall_height_min: 1.0           # [m] wall segments outside [min, max] height are dropped (Sec. 5.4)
  wall_height_max: 2.3           # [m] (Sec. 5.4)
  # --- nearest-neighbour association (Sec. 5.4; gates: project) ---
  brick_gate_xy: 0.3             # [m] horizontal gate, under half the 0.67 m spacing of RED bricks in a row (Sec. 1.2)
  brick_gate_z: 0.3              # [m] vertical gate: 1.5 brick heights (UGV pillars, Sec. 5.2)
  brick_heading_gate: 0.5        # [rad] larger heading innovations correct the position only (wrong orientations, Fig. 11)
  wall_gate_lateral: 0.5         # [m] mean distance of a detection's endpoints from the hypothesis line (projection, Sec. 5.4)
  wall_gate_heading: 0.35        # [rad] max heading difference (mod pi) for a wall match
  wall_min_overlap: 0.5          # [-] overlap / union of the projected intervals: "lengths matter" (Sec. 5.4)
  wall_max_length: 8.0           # [m] longer wall detections are rejected as invalid (a channel is 4 m, Sec. 1.2)
  # --- measurement noise (1 sigma at detection weight 1; divided by max(weight, min_weight)) ---
  brick_sigma_xy: 0.15           # [m] brick position (project: from 4.5 m scanning altitude, Sec. 5.1/8.1)
  brick_sigma_z: 0.10            # [m]
  brick_sigma_heading: 0.15      # [rad]
  wall_sigma_xy: 0.30            # [m] wall centre (RealSense RMS ~0.6 m in depth at 4.5 m, Sec. 5.2)
  wall_sigma_z: 0.30             # [m] wall height
  wall_sigma_heading: 0.10       # [rad]
  wall_sigma_length: 0.50        # [m]
  min_weight: 0.05               # [-] floor of the detection weight used to scale the noise
  # --- process noise: random walk so hypotheses follow GPS drift (Sec. 5.4, 8.5) ---
  process_noise_xy: 0.005        # [m^2/s] (project: ~0.5 m over a 60 s revisit)
  process_noise_z: 0.001         # [m^2/s]
  process_noise_heading: 0.0005  # [rad^2/s]
  process_noise_length: 0.001    # [m^2/s]
  # --- periodic merge of nearby hypotheses, weighted by correction counts (Sec. 5.4) ---
  merge_period: 2.0              # [s] how often the node merges (0: never)
  brick_merge_distance: 0.3      # [m] same-colour bricks closer than this are one object (project, = gate)
  brick_merge_dz: 0.3            # [m]
  max_hypotheses: 5000           # [-] cap; the least corrected, oldest hypothesis goes first (project)

bricks:                    # topological map of the UAV brick stack (Sec. 5.5, 8.1)
  min_corrections: 6             # [-] drop objects with fewer corrections (Sec. 5.5: "empirically set to 6")
  same_brick_distance: 0.3       # [m] hypotheses of different colours this close are one brick voting on its colour (project: blue read as green, Sec. 8.1)
  max_height: 1.0                # [m] bricks higher than this are on the wall, not a stack (project; Sec. 8.5 earlier restarts; UGV pillars <= 0.8 m, Sec. 5.2)
  wall_clearance: 1.5            # [m] bricks this close to a mapped channel are on the wall (project; Sec. 8.5)
  exclusion_margin: 0.5          # [m] bricks inside the take-off area grown by this are false positives (project; Sec. 8.1)
  min_bricks: 10                 # [-] fewer usable bricks: no stack can be mapped (project)
  keep_distance: 6.0             # [m] keep bricks this close to a GMM cluster mean (Sec. 5.5)
  median_outlier_distance: 8.0   # [m] iterative median: drop bricks farther from the median (Sec. 5.5)
  median_max_iterations: 10      # [-] (Sec. 5.5 "limited number of iterations"; issue 5)
  median_tolerance: 0.01         # [m] the median has converged when it moves less (project)
  min_width_ratio: 1.3           # [-] the UAV stack must be this much wider (PCA minor std) than the other cluster (project; Sec. 5.5 "the wider one")
  min_stack_gap: 1.5             # [m] two GMM clusters closer than this are one stack split in two (project)
  stack_size_tolerance: 1.5      # [m] allowed excess of the brick-centre extent over the 8 x 4 m stack (Sec. 1.2)
  stack_pad: 0.4                 # [m] the stack polygon extends this far beyond the outermost brick centres (project)
  row_gap: 0.33                  # [m] lateral gap that separates two brick rows (project: half the 0.67 m row spacing, Sec. 1.2)
  min_line_bricks: 2             # [-] a colour needs this many bricks for a brick line (project)
  gmm_seed: 0                    # [-] GaussianMixture random_state: the map is repeatable (project)
  gmm_inits: 3                   # [-] GaussianMixture n_init (project)

walls:                     # topological map of the UAV 'W' wall (Sec. 5.5, 8.1)
  min_corrections: 1             # [-] drop walls without corrections (Sec. 5.5)
  median_outlier_distance: 10.0  # [m] iterative median: drop wall centres farther (Sec. 5.5)
  median_max_iterations: 10      # [-] (issue 5)
  median_tolerance: 0.01         # [m] (project)
  cluster_distance: 3.0          # [m] horizontal distance to join a cluster (Sec. 5.5)
  cluster_heading: 0.5           # [rad] heading distance to join a cluster (Sec. 5.5)
  intersection_max_distance: 6.0 # [m] keep line intersections this close to both channel centres (Sec. 5.5)
  intersection_min_angle: 0.7    # [rad] keep intersections of lines at least this far from parallel (Sec. 5.5)
  length_tolerance: 1.0          # [m] a mapped channel's length must be 4 m +- this (Sec. 1.2; project)
  weak_cluster_ratio: 0.5        # [-] with more than 4 clusters, ones with less support than this x the 4th strongest are dropped (project)
