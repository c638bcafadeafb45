# Mesh settings with a Fast DDS discovery server (start it with
#   fastdds discovery -i 0 -l 192.0.2.1 -p 11811 ).
# Several servers: "A:P;B:Q" (ids 0, 1, ... as in ROS_DISCOVERY_SERVER).
mesh:
  domain_id: 0
  drone: drone1
  discovery: server
  discovery_server: "192.0.2.1:11811"
  transport: udp
  # true only for tools that must see every endpoint (orcamesh_monitor sets it itself): a plain
  # client is told only of endpoints matching its own.
  discovery_super_client: false
