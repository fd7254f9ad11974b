# A ROS camera_info file as camera_calibration writes it (hand-written for the tests).
image_width: 1280
image_height: 720
camera_name: narrow_stereo/left
camera_matrix:
  rows: 3
  cols: 3
  data: [912.4516, 0, 641.0323, 0, 911.0845, 362.7171, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.3421, 0.1289, 0.000812, -0.000319, -0.0227]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [842.1, 0, 640.2, 0, 0, 871.3, 361.9, 0, 0, 0, 1, 0]
