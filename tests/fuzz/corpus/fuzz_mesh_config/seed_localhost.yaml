# Mesh settings for processes on one host (the default when no --config is given).
# Every key is optional; see orcamesh/mesh/config.hpp for units and ranges.
mesh:
  domain_id: 0
  drone: drone1              # override per process with --drone
  discovery: localhost       # nothing leaves loopback, no multicast
  transport: shm_udp         # shared memory for data, UDP on 127.0.0.1 for discovery
  socket_buffer_bytes: 4194304
  shm_segment_bytes: 8388608
  stats_period_s: 1.0
