# The world: the discovery server, the simulator (the physical world and the drones' sensors
# and flight controllers), one pilot per drone, the ground-truth logger, the monitor and the
# live view (the flight in a browser).
# None of these is in a drone's control path except as the hardware stand-in it replaces
# (camera, odometry and flight controller in sim; the human operator in pilot).
#
# Containers, on the world host (address 10.0.0.1, say):
#   ORCAMESH_WORLD_ADDR=10.0.0.1 docker-compose -p world -f deploy/compose/world.yaml up -d
#   ... --profile four  adds the pilots of drone3 and drone4, --profile eight those of drone3..8,
#   --profile twelve those of drone3..12
# Local processes, the same file:
#   build/common/launcher/orcamesh_launch -f deploy/compose/world.yaml \
#     --bin-dir build/services --map /etc/orcamesh=deploy --map /var/lib/orcamesh=run \
#     --map /run/secrets/orcamesh=$PKI
#
# Variables (all have defaults):
#   ORCAMESH_IMAGE             image, default orcamesh:latest
#   ORCAMESH_NETWORK           the deployment's docker network (created once by the operator,
#                              external here), default orcamesh
#   ORCAMESH_ADDR              the world's address on it; set ORCAMESH_WORLD_ADDR to the same
#                              when the discovery server is used. Empty: the network picks one
#   ORCAMESH_SHM_SIZE          size of the world's /dev/shm, default 256m (up to 12 participants'
#                              8 MiB shared-memory segments)
#   ORCAMESH_DOMAIN            DDS domain id, default 0
#   ORCAMESH_WORLD_ADDR        address the discovery server listens on, default 127.0.0.1;
#                              every drone host sets ORCAMESH_DISCOVERY_SERVER=<this>:PORT
#   ORCAMESH_DISCOVERY_PORT    default 11811
#   ORCAMESH_DISCOVERY         peers (default) | localhost | server (insecure only: Fast DDS 2.9
#                              cannot reach a secured discovery server; the discovery service
#                              below runs for such deployments and is idle otherwise)
#   ORCAMESH_SECURITY_DIR      the DDS Security directory (deploy/security/make-pki.sh), default
#                              /etc/orcamesh/security, mounted at /run/secrets/orcamesh
#   ORCAMESH_INSECURE          1: no DDS Security, development only (default 0)
#   ORCAMESH_PEERS             peers mode: comma-separated addresses of the drone hosts
#   ORCAMESH_TRANSPORT         shm_udp (default) | udp
#   ORCAMESH_SCENARIO          plain scenario file for the sim, the pilots and the logger (its
#                              seed goes into the database's run metadata; the drones' services
#                              take the same file, see drone.yaml), default
#                              /etc/orcamesh/scenarios/head_on.yaml. Trial K of an experiment:
#                              `orcamesh_experiments EXPERIMENT --write-trial K --out FILE`
#   ORCAMESH_RUN_DIR           where the logger writes its databases, default /var/lib/orcamesh
#   ORCAMESH_SIM_NICE          the simulator's nice value, default -5 (it stands in for physics)
#   ORCAMESH_SIM_RT_PRIORITY   SCHED_FIFO priority of the simulator's physics and camera threads,
#                              default 20; 0 leaves them time-shared
#   ORCAMESH_SIM_START_GATE    who the world waits for before its clock starts, default
#                              drones,pilots,logger; none: start at once
#   ORCAMESH_LIVEVIEW_LISTEN   HOST:PORT the live view serves its page on, default
#                              127.0.0.1:8090 (see the liveview service)
#
# Discovery without multicast: unicast initial peers (every host's address in ORCAMESH_PEERS),
# or, insecure only, `fastdds discovery` (Fast DDS discovery server, from the fastdds-tools
# package) as the one address every participant is given.
#
# Namespaces and confinement as in drone.yaml: the world is one network and IPC namespace, the
# discovery service's (it runs in every mode, idle unless discovery is server, and restarts
# always); every other service joins it, so shared memory carries data among the world's
# processes and UDP between the world and the drones. Every service runs as uid/gid 10001 with
# no capability, no privilege gain and a read-only root filesystem; the logger writes only its
# run folder (ORCAMESH_RUN_DIR, which must be writable by uid 10001); the simulator's real-time
# threads and nice -5 are allowed by its limits (rtprio 20, nice 25 = down to -5), not by a
# capability. ORCAMESH_TRANSPORT=udp avoids /dev/shm.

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

# Every service but discovery: in the world's network and IPC namespaces, the discovery
# service's.
x-orcamesh-world-service: &orcamesh-world-service
  <<: *orcamesh-service
  ipc: "service:discovery"
  network_mode: "service:discovery"

services:
  discovery:
    <<: *orcamesh-service
    ipc: shareable
    shm_size: ${ORCAMESH_SHM_SIZE:-256m}
    networks:
      mesh:
        ipv4_address: ${ORCAMESH_ADDR:-}
    command:
      - fastdds
      - discovery
      - -i
      - "0"
      - -l
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}
      - -p
      - ${ORCAMESH_DISCOVERY_PORT:-11811}
    restart: always
    # fast-discovery-server removes its shared-memory segments on SIGINT only: stopped with
    # SIGTERM it leaves its port files and segment in /dev/shm (seen in the experiment runner's
    # private /dev/shm, deploy/run-experiment-mesh.sh).
    stop_signal: SIGINT

  groundtruth_logger:
    <<: *orcamesh-world-service
    command:
      - /usr/local/bin/orcamesh_groundtruth_logger
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - world
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    # One database per run, groundtruth_<utc>.db in the run folder (the logger refuses to
    # overwrite one, so a restart starts a new file instead of failing).
    working_dir: ${ORCAMESH_RUN_DIR:-/var/lib/orcamesh}
    volumes:
      - ${ORCAMESH_SECURITY_DIR:-/etc/orcamesh/security}:/run/secrets/orcamesh:ro
      - ${ORCAMESH_RUN_DIR:-/var/lib/orcamesh}:${ORCAMESH_RUN_DIR:-/var/lib/orcamesh}
    # Listed before the simulator: with no other order between them, both docker-compose and
    # orcamesh_launch start it first, so the first motion-capture frames are recorded.
    depends_on: [discovery]

  sim:
    <<: *orcamesh-world-service
    command:
      - /usr/local/bin/orcamesh_sim
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - world
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
      - --nice
      - ${ORCAMESH_SIM_NICE:--5}
      - --rt-priority
      - ${ORCAMESH_SIM_RT_PRIORITY:-20}
      - --start-gate
      - ${ORCAMESH_SIM_START_GATE:-drones,pilots,logger}
    # The world never waits for a CPU: the simulator runs ahead of the services under test on a
    # busy machine. Its physics and camera threads run SCHED_FIFO (priority 20 and 19; they sleep
    # between ticks and use a few percent of a core), its DDS threads (the vehicles' command
    # intake) at 10 with the drones' control path, the rest of it at nice -5; both allowed by its
    # limits below (no capability), and where refused (or the container runtime gives no
    # real-time budget) the simulator says so and runs time-shared. ORCAMESH_SIM_RT_PRIORITY=0 / ORCAMESH_SIM_NICE=0 turn them off.
    # The world's clock starts when every cooperative drone's services, every pilot and the
    # logger have joined (at most 30 s; services/sim/include/orcamesh/sim/start_gate.hpp), so a
    # flight starts as the scenario says whatever order the hosts come up in;
    # ORCAMESH_SIM_START_GATE=none starts it at once.
    ulimits:
      rtprio: 20
      nice: 25
    depends_on: [discovery]

  pilot_drone1:
    <<: *orcamesh-world-service
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone1
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone2:
    <<: *orcamesh-world-service
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone2
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone3:
    <<: *orcamesh-world-service
    profiles: [four, eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone3
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone4:
    <<: *orcamesh-world-service
    profiles: [four, eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone4
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone5:
    <<: *orcamesh-world-service
    profiles: [eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone5
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone6:
    <<: *orcamesh-world-service
    profiles: [eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone6
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone7:
    <<: *orcamesh-world-service
    profiles: [eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone7
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone8:
    <<: *orcamesh-world-service
    profiles: [eight, twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone8
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone9:
    <<: *orcamesh-world-service
    profiles: [twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone9
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone10:
    <<: *orcamesh-world-service
    profiles: [twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone10
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone11:
    <<: *orcamesh-world-service
    profiles: [twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone11
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  pilot_drone12:
    <<: *orcamesh-world-service
    profiles: [twelve]
    command:
      - /usr/local/bin/orcamesh_pilot
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - drone12
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  monitor:
    <<: *orcamesh-world-service
    # In a container there is no terminal: a plain-text report every few seconds goes to the
    # container's log (docker-compose logs -f monitor). For the live view, run
    # orcamesh_monitor on a terminal with the same discovery options.
    command:
      - /usr/local/bin/orcamesh_monitor
      - --plain
      - --period
      - "5"
      - --drone
      - world
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

  liveview:
    <<: *orcamesh-world-service
    # The flight in a browser (services/liveview): http://${ORCAMESH_LIVEVIEW_LISTEN}/, read-only
    # on DDS (identity world.liveview: reads rt/*, writes nothing). It listens on the world's
    # loopback by default; in a container that is the world's own namespace, so to open the page
    # from elsewhere set ORCAMESH_LIVEVIEW_LISTEN to the world's address (ORCAMESH_ADDR:8090) on
    # the deployment's network, which only the operator's machines should reach.
    command:
      - /usr/local/bin/orcamesh_liveview
      - --listen
      - ${ORCAMESH_LIVEVIEW_LISTEN:-127.0.0.1:8090}
      - --scenario
      - ${ORCAMESH_SCENARIO:-/etc/orcamesh/scenarios/head_on.yaml}
      - --drone
      - world
      - --domain
      - ${ORCAMESH_DOMAIN:-0}
      - --discovery
      - ${ORCAMESH_DISCOVERY:-peers}
      - --discovery-server
      - ${ORCAMESH_WORLD_ADDR:-127.0.0.1}:${ORCAMESH_DISCOVERY_PORT:-11811}
      - --peers
      - ${ORCAMESH_PEERS:-127.0.0.1}
      - --transport
      - ${ORCAMESH_TRANSPORT:-shm_udp}
      - --qos-file
      - /etc/orcamesh/qos/orcamesh_qos.xml
    depends_on: [discovery]

networks:
  mesh:
    name: ${ORCAMESH_NETWORK:-orcamesh}
    external: true
