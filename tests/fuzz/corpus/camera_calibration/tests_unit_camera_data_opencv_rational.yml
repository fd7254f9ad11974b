%YAML:1.0
---
image_width: 2208
image_height: 1242
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.0619553222656250e+03, 0., 1.1072445068359375e+03, 0.,
       1.0616093750000000e+03, 6.1932879638671875e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ 2.1531e+00, 7.1282e-01, -1.2321e-04, 3.8712e-05, 1.9311e-02,
       2.5432e+00, 1.5982e+00, 1.5521e-01 ]
