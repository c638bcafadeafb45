mesh: &x
  b: *x
