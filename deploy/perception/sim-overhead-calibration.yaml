%YAML:1.0
---
# The synthetic overhead camera's calibration, in OpenCV's format (as
# opencv_interactive-calibration and cv::calibrateCamera's samples write it).
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1000., 0., 639.5, 0., 1000., 359.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
