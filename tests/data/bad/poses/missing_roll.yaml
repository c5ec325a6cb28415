table-side:
  x: 3
  "y": -1
  z: 2
  a_pan: -1.57
  a_tilt: -0.44
