# Mesh settings across hosts (or containers / network namespaces) without multicast.
# List the address of EVERY host of the mesh, this one included if several processes run here.
# A peer without port reaches the well-known ports of participant ids 0..31 on that host.
mesh:
  domain_id: 0
  drone: drone1
  discovery: peers
  peers: [192.0.2.10, 192.0.2.11]
  transport: udp             # shared memory does not cross hosts
  interfaces: []             # [] = every interface of this host; or e.g. [192.0.2.10]
