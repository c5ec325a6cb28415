table-side:
  x: 3
  "y": -1
  z: 2
  a_