table-side:
  table:
    ul: [469.1, 370.2]
    ur: somewhere
    lr: [962.7, 504.8]
    ll: [410.5, 492.6]
  origin:
    ul: [832.3, 478.4]
