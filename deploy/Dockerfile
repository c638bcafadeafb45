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

# Every service runs as orcamesh, uid/gid 10001, fixed so that the host can give it what it
# must read or write: the DDS Security material (deploy/security/make-pki.sh --group 10001) and
# the logger's run folder (a host folder owned by 10001). All processes of one IPC namespace
# (a drone's, the world's) are this one user, as Fast DDS shared memory needs (processes of
# different users never match over SHM). The image itself gives it nothing to write but
# /var/lib/orcamesh; the compose files run it with a read-only root filesystem.
RUN groupadd --system --gid 10001 orcamesh \
 && useradd --system --uid 10001 --gid 10001 --home-dir /var/lib/orcamesh --no-create-home \
            --shell /usr/sbin/nologin orcamesh \
 && chown orcamesh:orcamesh /var/lib/orcamesh
USER 10001:10001
WORKDIR /var/lib/orcamesh
CMD ["orcamesh_monitor", "--help"]
