image_width: 2048
image_height: 1088
camera_name: weldscan_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [ 3026.4127, 0.25, 1038.7781, 0.0, 3029.8123, 569.4512, 0.0, 0.0, 1.0 ]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [ -0.046812, 0.370345, 0.000123, -0.000456, -1.234567 ]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 ]
projection_matrix:
  rows: 3
  cols: 4
  data: [ 3026.4127, 0.25, 1038.7781, 0.0, 0.0, 3029.8123, 569.4512, 0.0, 0.0, 0.0, 1.0, 0.0 ]
