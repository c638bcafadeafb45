# orcamesh container image: Debian 12, the project's own install script, a Release build of the
# services, every executable installed to /usr/local/bin and the deploy/ folder (QoS profiles,
# configurations, scenarios) to /etc/orcamesh.
#
#   docker build -f deploy/Dockerfile -t orcamesh:latest .        (context: the repository root)
#
# One image serves every service; the compose files in deploy/compose/ pick the command.
# deploy/Dockerfile.dockerignore keeps local build trees and .git out of the context (BuildKit
# reads <Dockerfile>.dockerignore next to the Dockerfile).
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
# The dependency layer only changes when the install script does.
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN bash /src/deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DORCAMESH_BUILD_TESTS=OFF -DORCAMESH_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j"$(nproc)" \
 && find /build/services /build/common -type f -perm -u+x -name 'orcamesh_*' \
         -exec install -m 0755 {} /usr/local/bin/ \; \
 && mkdir -p /etc/orcamesh /var/lib/orcamesh \
 && cp -r /src/deploy/. /etc/orcamesh/ \
 && rm -rf /build

# Services run as root inside the container only because Fast DDS shared-memory segments in
# a shared /dev/shm (ipc: host) must belong to one user for all processes that use them
# (processes of different users never match over SHM).
WORKDIR /var/lib/orcamesh
CMD ["orcamesh_monitor", "--help"]
