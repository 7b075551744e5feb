# setup-planner-server image (docs/DEPLOY.md). Build from the repository root:
#   docker build -f docker/Dockerfile -t setup-planner:dev .
# Built and checked without a Docker daemon by scripts/container-test.sh (buildah; CI runs it).
# The build stage installs what CI installs (scripts/install-deps.sh) and builds the binaries
# with the same scripts/build.sh; the tests run on the host in CI (.ci/run) with the same scripts,
# so they are not built again here. The runtime stage carries the two binaries, the STEP worker
# beside them in bin/ (the only one that needs OpenCASCADE, core/cad/step_subprocess.h) and the
# shared libraries of `scripts/install-deps.sh --runtime` (ldd inside the image finds every one).

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
# three.js for the server's HTML page: install-deps.sh runs `npm ci` in web/ as
# web/package-lock.json pins it (node, npm and the npm registry), unless the context already
# carries web/node_modules exactly as the lock file pins it (scripts/container-test.sh does).
COPY web/ web/
# Root in the container: install-deps.sh calls apt-get without sudo.
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# Empty by default. scripts/container-test.sh passes a compiler cache it mounts at /ccache
# (SP_CMAKE_ARGS=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache), so a rebuild recompiles only what changed.
ARG SP_CMAKE_ARGS=
ARG CCACHE_DIR=
ARG CCACHE_BASEDIR=
# SP_BUILD_DIR pins the folder scripts/build.sh prints, so the COPY below finds it.
RUN SP_BUILD_DIR=/src/build SP_JOBS=2 SP_TARGETS="setup-planner-server setup-planner setup-planner-step-worker" \
    scripts/build.sh -DSP_BUILD_TESTS=OFF -DSP_BUILD_BENCH=OFF $SP_CMAKE_ARGS

FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
RUN useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin planner
COPY --from=build /src/build/server/setup-planner-server /usr/local/bin/setup-planner-server
COPY --from=build /src/build/client/setup-planner /usr/local/bin/setup-planner
COPY --from=build /src/build/app/setup-planner-step-worker /usr/local/bin/setup-planner-step-worker
USER 10001
EXPOSE 50051
# Health needs no token. A server with TLS also serves it in plaintext on its --probe-listen port;
# docker/compose.yaml points its healthcheck there.
HEALTHCHECK --interval=15s --timeout=5s --start-period=5s --retries=3 \
  CMD ["setup-planner", "health", "--server", "127.0.0.1:50051", "--timeout", "3"]
# Docker sends SIGTERM on stop: the server turns NOT_SERVING, drains for the grace period
# (keep it below the stop timeout) and exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["setup-planner-server"]
# All interfaces on purpose: inside a container, loopback is the container's own, so 127.0.0.1
# would answer nobody; the port is published (or not) by whoever runs the image. This default is
# plaintext and the server says so in a warning at start: docker/compose.yaml and docker/k8s.yaml
# add TLS and tokens (docs/DEPLOY.md, "TLS and client authentication").
CMD ["--listen", "0.0.0.0:50051", "--shutdown-grace-seconds", "20"]
