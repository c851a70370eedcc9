%YAML:1.0
---
# The synthetic onboard camera's calibration, in OpenCV's format: 640x480, a 70-degree
# horizontal field of view, no distortion.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 460., 0., 319.5, 0., 460., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
