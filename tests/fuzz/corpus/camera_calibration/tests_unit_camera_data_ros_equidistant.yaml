# A ROS camera_info file of a fisheye lens (equidistant = Kannala–Brandt k1..k4), block-sequence data.
image_width: 848
image_height: 800
camera_name: "t265_fisheye1"
camera_matrix:
  rows: 3
  cols: 3
  data:
    - 286.1809
    - 0.0
    - 421.3902
    - 0.0
    - 286.3456
    - 399.5723
    - 0.0
    - 0.0
    - 1.0
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [-0.0104716, 0.0471851, -0.0447411, 0.00837281]
