%YAML 1.2
---
image_width: 2048
image_height: 1088
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 3026.4126999999999, 0.25, 1038.7781, 0., 3029.8123000000001,
       569.45119999999997, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.046811999999999999, 0.37034499999999998,
       0.00012300000000000001, -0.00045600000000000003, -1.234567 ]
avg_reprojection_error: 0.19339999999999999
