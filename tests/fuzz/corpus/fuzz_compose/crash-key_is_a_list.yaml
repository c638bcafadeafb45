services:
  ? [a, b]
  : {command: x}
