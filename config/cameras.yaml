# Simulated cameras of one UAV (launch/sim_cameras.launch loads this file into the private
# namespace of both camera nodelets; each reads its own section and `scene`).  Units in brackets.
# The OCam calibration of the colour camera is config/bluefox_ocam.yaml; the mounts are
# config/uav_frames.yaml.

depth:                       # Intel RealSense D435 depth stream -> rgbd/depth/image_rect_raw (16UC1 [mm])
  mount: rgbd                # optical frame key in uav_frames.yaml; frame_id <UAV>/rgbd
  rate: 30.0                 # [Hz] paper Sec. 2: "848 x 480 px is used with 30 fps"
  width: 848                 # [px] paper Sec. 2
  height: 480                # [px]
  # Intrinsics [px], approximate: the Intel D435 datasheet gives a depth FOV of 87 (+-3) x 58 (+-1)
  # deg; D435 factory calibrations at 848 x 480 report fx = fy of about 420-430 px and a principal
  # point near the image centre.  fx = fy = 424 gives 90 x 59 deg, within the datasheet tolerance
  # and the paper's "approximately 90 x 58 deg" (Sec. 2).
  fx: 424.0
  fy: 424.0
  cx: 424.0
  cy: 240.0
  # The transparent acrylic channel wings "are rather randomly visible on depth measurements"
  # (paper Sec. 7.1): each wing is drawn in a frame with this probability [-] (project choice).
  wing_visible_prob: 0.5
  noise:
    enabled: true            # z^2 error and random dropouts (off: ideal depth, for tests)
    # RMS depth error = z^2 * subpixel / (fx * baseline) (Intel, "Best-Known-Methods for Tuning
    # Intel RealSense D400 Depth Cameras", 2018 = paper ref. [38]).  0.63 px reproduces the paper's
    # outdoor worst case of ~0.6 m RMS at the 4.5 m scanning altitude (Sec. 5.2).
    subpixel: 0.63           # [px] RMS disparity error
    baseline: 0.050          # [m] D435 stereo baseline (datasheet: 50 mm)
    correlation_px: 8        # [px] spacing of the spatially correlated noise field (project choice)
    dropout_fraction: 0.01   # [-] share of dropout_blob_px-square blobs lost per frame (project choice)
    dropout_blob_px: 4       # [px]
    left_band: true          # invalid band u < fx * baseline / z on the left (depth registered to the left imager)
    occlusion_shadows: true  # invalid where the right imager cannot see (left of nearer edges)
    min_range: 0.17          # [m] paper Sec. 5.2: "minimal detection distance of 0.175 m" at 848 x 480
    max_range: 10.0          # [m] paper Sec. 2: "range of up to 10 m"

fisheye:                     # mvBlueFOX-200w + Sunex DSL215 -> bluefox/image_raw (bgr8, 752 x 480)
  mount: bluefox             # optical frame key in uav_frames.yaml; frame_id <UAV>/bluefox
  rate: 20.0                 # [Hz] paper Sec. 2: "The camera is set to 20 fps"
  noise_sigma: 3.0           # [grey levels] per-pixel sensor noise (project choice)
  brightness_variation: 0.12 # [-] per-trial exposure gain drawn in 1 +- this from the seed (project choice)
  ambient: 0.55              # [-] light on faces turned away from the sun (project choice)
  sun_dir: [0.3, 0.2, 0.93]  # towards the sun, world frame (high desert sun; normalised)
  wing_alpha: 0.15           # [-] opacity of the acrylic wings in colour

scene:
  # Colours [B, G, R] of lit top faces (before exposure gain and noise).  Bricks lie inside the
  # paper's HSV ranges (Table 1; OpenCV H in [0, 180]): red H 0, S 217, V 200; green H 60, S 195,
  # V 170; blue H 106, S 217, V 200; plates white (S 0, V 245: Table 1 white is S <= 60, V >= 180).
  # ORANGE has no Table 1 range: H 14, S 233, V 230, between red (H <= 8) and the sand (H 19).
  # Sand: H 19, S 102, V 200: not white (S > 60) and outside the red/green/blue hues at every
  # brightness.  Structures are grey below the white V threshold.
  colours:
    brick_red: [30, 30, 200]
    brick_green: [40, 170, 40]
    brick_blue: [200, 110, 30]
    brick_orange: [20, 120, 230]
    plate: [245, 245, 245]
    uav_wall: [140, 140, 140]    # the 1.7 m wall blocks
    ugv_wall: [95, 105, 115]
    wing: [200, 190, 170]        # tint of the acrylic wings
    takeoff: [240, 240, 240]     # the white 20 x 5 m take-off rectangle
    uav_body: [35, 35, 35]       # carbon frame of the other UAVs
    uav_leg: [50, 50, 50]        # legs and gripper (the own UAV's are seen by its cameras)
    sky: [150, 160, 170]
    sand: [120, 170, 200]
  ground:
    fine_contrast: 0.15      # [-] grain and ripples: brightness within ~1 +- this
    coarse_contrast: 0.12    # [-] metre-scale brightness variation
  uav_model:                 # body frame FLU [m]; the feet are uav_frames.yaml landing_gear/feet
    leg_tops: [[0.10, 0.10, -0.05], [0.10, -0.10, -0.05], [-0.10, 0.10, -0.05], [-0.10, -0.10, -0.05]]
    leg_width: 0.015         # [m] square section of a leg (project choice, measured off Fig. 3 roughly)
    gripper: true            # rod + magnets under the centre (magnet face: uav_frames.yaml frames/gripper)
    magnet_height: 0.02      # [m]
    rod_width: 0.02          # [m]
    rod_top: -0.05           # [m] body z of the rod's top
    frame_size: [0.25, 0.25, 0.08]   # [m] centre plate of other UAVs
    arm_size: [0.65, 0.03, 0.03]     # [m] the two diagonal arms (650 mm wheelbase, Tarot 650)
