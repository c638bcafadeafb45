services:
  a: &x
    command: [x]
    b: *x
