# OCamCalib (Scaramuzza) model of the mvBlueFOX-200w + Sunex DSL215 fish-eye, 752 x 480 px
# (paper Sec. 2 and 5.3: "horizontal FOV of 185 deg ... we use the Ocam toolbox").
# Loaded by launch/sim_cameras.launch into <UAV>/bluefox/ocam: the simulated camera renders with
# it and the brick detector reads the same parameters (the CameraInfo on bluefox/camera_info
# carries them too: distortion_model "ocamcalib", D = [xc, yc, c, d, e, n_pol, pol..., n_invpol,
# invpol...]).
# Source: the public CTU-MRS calibration of a 752 x 480 mvBlueFOX fish-eye, ctu-mrs
# uvdar_gazebo_plugin, tmux/two_drones_uvdar/config/camera/ocam.yaml (pol, xc, yc, c, d, e).
# Conventions (OCamCalib cam2world/world2cam): image points are (row, col) with the centre of
# pixel (0, 0) at (0, 0); the camera looks along -z of the OCam frame (pol[0] < 0).
width: 752                  # [px]
height: 480                 # [px]
pol: [-259.5395, 0.0, 1.626945e-3, -2.328091e-6, 6.601777e-9]   # cam2world z(r) [px], r [px]
xc: 229.581672              # [px] distortion centre, row
yc: 364.430465              # [px] distortion centre, column
c: 1.000314                 # affine [row; col] = [[c, d], [e, 1]] [x; y] + [xc; yc]
d: -0.000012
e: -0.000158
fov_deg: 185.0              # [deg] full field of view (paper Sec. 5.3); beyond fov/2 the image is black
# world2cam rho(theta) [px], theta = atan(z / sqrt(x^2 + y^2)) [rad]: fitted by scripts/ocam_invpol.py
# (degree 8, largest error 0.008 px up to fov/2 + 2 deg; the camera nodelet refuses to start if
# the round trip exceeds 0.1 px).  The source file's own 10-term invpol agrees to < 0.1 px.
invpol: [388.56090356638066, 220.92945417723035, -11.113308445566636, 20.756421669480183, -25.572256674685704, -85.97672978124899, -70.00674615043943, -23.491786548557855, -2.775308473023786]
