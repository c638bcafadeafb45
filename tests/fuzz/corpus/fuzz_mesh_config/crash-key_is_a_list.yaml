mesh:
  ? [a]
  : 1
