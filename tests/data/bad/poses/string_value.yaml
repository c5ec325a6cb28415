table-side:
  x: 3
  "y": -1
  z: two
  a_pan: -1.57
  a_tilt: -0.44
  a_roll: 0
