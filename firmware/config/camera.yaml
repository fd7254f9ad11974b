# Example calibration for the example configs (node-v4l2.yaml, node-libcamera.yaml, node-lcm.yaml): a
# 1280x960 camera with a 4 mm lens on 3.75 um pixels, in ROS camera_info YAML. Replace it with your camera's
# own (`fidpose calib`, or ROS camera_calibration / cv::calibrateCamera output).
image_width: 1280
image_height: 960
camera_name: fidpose_example
camera_matrix:
  rows: 3
  cols: 3
  data: [1066.7, 0, 639.5, 0, 1066.7, 479.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1066.7, 0, 639.5, 0, 0, 1066.7, 479.5, 0, 0, 0, 1, 0]
