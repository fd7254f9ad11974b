%YAML:1.0
---
calibration_time: "Tue 12 Mar 2024 10:15:02 CET"
nr_of_frames: 3
image_width: 1920
image_height: 1080
board_width: 9
board_height: 6
square_size: 2.5000000372529030e-02
# flags:  +fix_skew +recompute_extrinsic
flags: 14
fisheye_model: 1
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.2197814941406250e+02, 0., 9.6021911621093750e+02, 0.,
       6.2131152343750000e+02, 5.4037329101562500e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ -2.1336457133293152e-02, 3.0154585838317871e-02,
       -1.7420297861099243e-02, 2.6802900247275829e-03 ]
avg_reprojection_error: 3.1203416287899017e-01
per_view_reprojection_errors: !!opencv-matrix
   rows: 3
   cols: 1
   dt: f
   data: [ 3.0121374130249023e-01, 3.1812012195587158e-01,
       3.1672215461730957e-01 ]
# a set of 6-tuples (rotation vector + translation vector) for each view
extrinsic_parameters: !!opencv-matrix
   rows: 3
   cols: 6
   dt: d
   data: [ 1.2e-01, -2.3e-01, 3.1e+00, 1.0e-01, 2.0e-01, 5.1e-01,
       1.3e-01, -2.1e-01, 3.0e+00, 1.1e-01, 2.1e-01, 5.2e-01,
       1.1e-01, -2.2e-01, 3.1e+00, 1.2e-01, 2.2e-01, 5.3e-01 ]
image_points: !!opencv-matrix
   rows: 2
   cols: 2
   dt: "2f"
   data: [ 1.0e+02, 2.0e+02, 1.1e+02, 2.1e+02, 1.2e+02, 2.2e+02, 1.3e+02,
       2.3e+02 ]
