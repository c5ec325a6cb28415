front:
  table:
    ul: [10, 20]
pov:
  1200:
    table: {ul: [100.5, 200], ur: null}
  45:
    counter:
      ll: [300, 400]
