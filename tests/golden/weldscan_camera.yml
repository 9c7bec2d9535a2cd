%YAML:1.0
---
image_width: 2048
image_height: 1088
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 3026.4127, 0.25, 1038.7781, 0.0, 3029.8123, 569.4512, 0.0, 0.0, 1.0 ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.046812, 0.370345, 0.000123, -0.000456, -1.234567 ]
avg_reprojection_error: 0.1934
