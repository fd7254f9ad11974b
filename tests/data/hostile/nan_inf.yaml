%YAML:1.0
---
image_width: 1024
image_height: 768
camera_matrix: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [.nan, 0, 512, 0, .inf, 384, 0, 0, 1]
distortion_coefficients: !!opencv-matrix
  rows: 1
  cols: 5
  dt: d
  data: [0, 0, 0, 0, 0]
