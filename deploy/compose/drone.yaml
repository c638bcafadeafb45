# One drone's control path: detector -> estimator -> avoidance (see ../../README.md, DESIGN.md).
# Every process of this file reads and writes only rt/${DRONE}/... topics.
#
# Containers (one drone per host, the world elsewhere):
#   DRONE=drone2 ORCAMESH_ADDR=10.0.0.3 ORCAMESH_PEERS=10.0.0.1,10.0.0.2,10.0.0.3 \
#     ORCAMESH_SECURITY_DIR=/etc/orcamesh-pki docker-compose -p drone2 -f deploy/compose/drone.yaml up -d
#   (the network ORCAMESH_NETWORK and the material's group: deploy/compose/README.md)
# Local processes, the same file (build tree instead of /usr/local/bin, deploy/ instead of
# /etc/orcamesh):
#   DRONE=drone2 build/common/launcher/orcamesh_launch -f deploy/compose/drone.yaml \
#     --bin-dir build/services --map /etc/orcamesh=deploy --map /run/secrets/orcamesh=$PKI
#
# Variables (all but DRONE have defaults):
#   DRONE                      drone id, drone1 ... (required)
#   ORCAMESH_IMAGE             image, default orcamesh:latest
#   ORCAMESH_NETWORK           the deployment's docker network (created once by the operator,
#                              external here), default orcamesh
#   ORCAMESH_ADDR              this drone's address on it (what the other hosts list in
#                              ORCAMESH_PEERS); empty: the network's IPAM picks one
#   ORCAMESH_SHM_SIZE          size of the drone's /dev/shm, default 128m (three participants'
#                              8 MiB shared-memory segments and the images in flight)
#   ORCAMESH_DOMAIN            DDS domain id, default 0
#   ORCAMESH_SECURITY_DIR      the DDS Security directory deploy/security/make-pki.sh made for
#                              the deployment's drones (CA, identities, permissions, governance),
#                              default /etc/orcamesh/security; mounted at /run/secrets/orcamesh
#   ORCAMESH_INSECURE          1: no DDS Security, development only (default 0)
#   ORCAMESH_DISCOVERY         peers (default) | localhost | server (insecure only: Fast DDS
#                              2.9 cannot reach a secured discovery server)
#   ORCAMESH_DISCOVERY_SERVER  ADDR:PORT of `fastdds discovery` (world.yaml's discovery
#                              service), default 127.0.0.1:11811
#   ORCAMESH_PEERS             peers mode: comma-separated addresses of the other hosts
#   ORCAMESH_TRANSPORT         shm_udp (default) | udp
#   ORCAMESH_SCENARIO          plain scenario file, with an optional pipeline: section, every
#                              service of this file takes its core parameters from, exactly as
#                              the in-process trial runner does (drone::load_drone_setup):
#                              detector (camera intrinsics, tag map and sizes, decimate, margin),
#                              estimator (camera mount, vehicle lag, noise, track lifetimes),
#                              avoidance (ORCA ellipsoid, horizon, max speed, deadlines). The same
#                              file the world runs; default /etc/orcamesh/scenarios/head_on.yaml.
#                              Trial K of an experiment: `orcamesh_experiments EXPERIMENT
#                              --write-trial K --out FILE` writes it (deploy/run-experiment-mesh.sh)
#   ORCAMESH_RT_PRIORITY       SCHED_FIFO priority of every thread of the detector, estimator
#                              and avoidance (Fast DDS's too), default 10; 0 = time-shared
#   ORCAMESH_STATES_ON         inputs (default): the estimator publishes relative_states after
#                              every detection frame and odometry sample, so the avoidance
#                              commands at 90 Hz; frames: after every frame (30 Hz; on odometry
#                              while frames are missing): the control path writes 120 samples a
#                              second instead of 300, for many drones on one machine
# --config is not passed: it would only carry a mesh: section, and every mesh setting is given
# on the command line here.
#
# Discovery needs no multicast across hosts: every participant has the other hosts as unicast
# initial peers (ORCAMESH_PEERS), or, insecure only, is a client of the world's discovery server.
#
# Namespaces: the drone is one network and IPC namespace, its detector's (ipc: shareable, its own
# address on ORCAMESH_NETWORK); the estimator and the avoidance join it (network_mode and ipc
# "service:detector"). Fast DDS takes participants whose IPv4 addresses hash to the same host id
# to be on one host and then moves their data only through /dev/shm: the three services of the
# drone share both, so shared memory carries detections, states and commands between them,
# while the world and the other drones have other addresses, so everything between them (the
# 30 Hz images from the simulator included) goes over UDP. No host network, IPC or PID
# namespace: a drone and the world on one machine with the host's network but their own
# /dev/shm would match over SHM and lose every sample. ORCAMESH_TRANSPORT=udp: nothing in /dev/shm.
#
# Confinement: every service runs as the image's user orcamesh (uid/gid 10001), with no
# capability (cap_drop ALL), no privilege gain (no-new-privileges) and a read-only root
# filesystem (nothing of a drone writes a file: /dev/shm is its own mount, /tmp a tmpfs). The
# real-time priority needs no capability: RLIMIT_RTPRIO (ulimits rtprio 20) lets an unprivileged
# process take SCHED_FIFO up to 20. The security material must be readable by gid 10001
# (make-pki.sh --group 10001).

x-orcamesh-service: &orcamesh-service
  image: ${ORCAMESH_IMAGE:-orcamesh:latest}
  build:
    context: ../..
    dockerfile: deploy/Dockerfile
  init: true
  restart: on-failure
  stop_signal: SIGTERM
  stop_grace_period: 5s
  # DDS Security (deploy/security/README.md): the directory deploy/security/make-pki.sh made,
  # ORCAMESH_SECURITY_DIR on the host, read-only at /run/secrets/orcamesh; every process takes
  # its identity (<namespace>.<participant>) and permissions from it. ORCAMESH_INSECURE=1 runs
  # without it, for development only (each process says so when it starts).
  environment: &orcamesh-environment
    ORCAMESH_SECURITY_DIR: /run/secrets/orcamesh
    ORCAMESH_INSECURE: ${ORCAMESH_INSECURE:-0}
  volumes:
    - ${ORCAMESH_SECURITY_DIR:-/etc/orcamesh/security}:/run/secrets/orcamesh:ro
  user: "10001:10001"
  read_only: true
  tmpfs: [/tmp]
  cap_drop: [ALL]
  security_opt: [no-new-privileges:true]
  # The control path runs SCHED_FIFO (ORCAMESH_RT_PRIORITY, below the simulator's 20): a
  # time-shared process woken by a frame may wait milliseconds for a CPU on a busy machine.
  # Allowed up to priority 20 by the limit, without CAP_SYS_NICE; where it is refused (a higher
  # priority, or a container runtime with no real-time budget) each service says so and runs
  # time-shared.
  ulimits:
    rtprio: 20

services:
  detector:
    <<: *orcamesh-service
    # The drone's network and IPC namespaces (see the top of this file). A restarted detector
    # gets new ones and leaves the other two cut off (they hover): restart the project then
    # (deploy/compose/README.md).
    ipc: shareable
    shm_size: ${ORCAMESH_SHM_SIZE:-128m}
    networks:
      mesh:
        ipv4_address: ${ORCAMESH_ADDR:-}
    command:
      - /usr/local/bin/orcamesh_detector
      - --rt-priority
      - ${ORCAMESH_RT_PRIORITY:-10}
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - ${DRONE:?set DRONE to the drone id, e.g. DRONE=drone1}
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_DISCOVERY_SERVER:-127.0.0.1:11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml

  estimator:
    <<: *orcamesh-service
    ipc: "service:detector"
    network_mode: "service:detector"
    command:
      - /usr/local/bin/orcamesh_estimator
      - --rt-priority
      - ${ORCAMESH_RT_PRIORITY:-10}
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --states-on
      - ${ORCAMESH_STATES_ON:-inputs}
      - --drone
      - ${DRONE:?set DRONE to the drone id, e.g. DRONE=drone1}
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_DISCOVERY_SERVER:-127.0.0.1:11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [detector]

  avoidance:
    <<: *orcamesh-service
    ipc: "service:detector"
    network_mode: "service:detector"
    command:
      - /usr/local/bin/orcamesh_avoidance
      - --rt-priority
      - ${ORCAMESH_RT_PRIORITY:-10}
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - ${DRONE:?set DRONE to the drone id, e.g. DRONE=drone1}
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_DISCOVERY_SERVER:-127.0.0.1:11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    # The avoidance failsafe (hover while relative states are missing) covers the time the
    # estimator is down; it starts after the estimator only so that start-up is quiet.
    depends_on: [estimator]

networks:
  mesh:
    name: ${ORCAMESH_NETWORK:-orcamesh}
    external: true
