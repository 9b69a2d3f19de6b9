# Rigid sensor and gripper mounts of one UAV, in the body frame uavN/fcu (FLU: x forward,
# y left, z up; origin at the centre of the frame plate) [m, rad].
# Rotations are roll, pitch, yaw applied as R = Rz(yaw) Ry(pitch) Rx(roll) (tf / URDF convention).
# Camera frames are optical frames (z along the optical axis, x image right, y image down).
# Sources: paper Sec. 2 and Fig. 3 (Tarot 650 Sport: 650 mm motor-to-motor wheelbase, so motors
# at 0.23 m along both axes in the X configuration; RealSense "mounted under one of the motors and
# rotated towards the geometric center"; mvBlueFOX and Garmin "on the left side of the platform";
# magnet gripper on a sprung rod under the centre). The exact offsets are not published: the values
# below are measured off Fig. 3 to about +-3 cm and are documented as such.
frames:
  rgbd:                      # Intel RealSense D435 depth optical frame, under the front-right motor
    xyz: [0.23, -0.23, -0.08]
    rpy: [-3.0175508, 0.1230985, 0.0076542]   # down-facing, tilted 10 deg toward the centre; image x
                             # (the 87 deg axis) along body x, image y (58 deg) to the body's right.
                             # Sec. 7.1: the place detection "assumes the wall segment is already
                             # aligned with the wider axis of the camera image", and the brick is held
                             # along body x over the channel.  (Sessions 1-6 had image x across body x:
                             # the view along the channel reached 0.81 m ahead of the body; GREEN and
                             # BLUE spots rarely fit.  bench_detect.py --only place: complete spots
                             # 423 -> 657 of 1008 frames, median error 0.034 -> 0.023 m.)
  bluefox:                   # mvBlueFOX-200w + Sunex DSL215 fish-eye, left side, looking down
    xyz: [0.05, 0.17, -0.10]
    rpy: [3.14159265, 0.0, -1.57079633]       # image top = body forward
  garmin:                    # Garmin LIDAR-Lite v3, left side; the ray is the frame's +x axis
    xyz: [-0.05, 0.17, -0.10]
    rpy: [0.0, 1.57079633, 0.0]               # +x points down
  gripper:                   # face of the two YJ-40/20 magnets (frame origin on the magnet face)
    xyz: [0.0, 0.0, -0.32]
    rpy: [0.0, 0.0, 0.0]
# Landing gear: four feet in the body frame [m].  The legs reach 0.10 m below the magnet face, so
# the UAV stands on its legs on flat ground, and the feet straddle a 0.20 m wide brick when the body
# x axis is aligned with the brick (0.15 m clearance each side): the magnet touches the plate first
# (paper Sec. 2: "landing on a brick gripper-first"), and a grasp that misses the brick ends with
# the feet on the ground, the weight transfer the grasping aborts watch for (paper Sec. 6).
landing_gear:
  feet: [[0.25, 0.25, -0.42], [0.25, -0.25, -0.42], [-0.25, 0.25, -0.42], [-0.25, -0.25, -0.42]]
gripper:
  spring_travel: 0.05        # [m] compression of the sprung magnet rod before the rod is rigid
  magnet_size: [0.10, 0.06]  # [m] footprint of the two magnets side by side (YJ-40/20: 40 mm dia.)
