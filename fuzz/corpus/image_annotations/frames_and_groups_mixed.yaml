pov:
  12:
    table: {ul: [1, 2]}
  table: {ul: [3, 4]}
