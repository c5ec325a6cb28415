table-side:
  table:
    ul: [469.1, 370.2]
    ur: [881.1, 