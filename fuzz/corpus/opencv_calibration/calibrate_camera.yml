%YAML:1.0
---
calibration_time: "Thu 18 Dec 2025 10:01:00 CET"
image_width: 1280
image_height: 720
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: f
   data: [ 7.51200012e+02, 0., 6.41500000e+02, 0., 7.49799988e+02,
       3.58250000e+02, 0., 0., 1. ]
distortion_coefficients: [ 9.03886110e-02, -1.89294115e-01, 1.2e-03, -7.0e-04, 2.0e-02 ]
avg_reprojection_error: 3.1e-01
rvec: [ [ 1.9 ], [ -0.45 ], [ 0.31 ] ]
tvec: &t [ 0.12, 0.35, 2.7 ]
