# setup-planner-server image (docs/DEPLOY.md). Build from the repository root:
#   docker build -f docker/Dockerfile -t setup-planner:dev .
# The build stage runs exactly what CI runs (scripts/install-deps.sh, then scripts/test.sh, which
# configures and builds with scripts/build.sh and runs every test with CTest), so an image only
# exists for a tree whose tests pass. The runtime stage carries the two binaries and the shared
# libraries of `scripts/install-deps.sh --runtime` (checked with ldd, docs/DEPLOY.md).

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
# Root in the container: install-deps.sh calls apt-get without sudo.
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# SP_BUILD_DIR pins the folder scripts/build.sh prints, so the COPY below finds it.
RUN SP_BUILD_DIR=/src/build SP_JOBS=2 scripts/test.sh

FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
RUN useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin planner
COPY --from=build /src/build/server/setup-planner-server /usr/local/bin/setup-planner-server
COPY --from=build /src/build/client/setup-planner /usr/local/bin/setup-planner
USER 10001
EXPOSE 50051
HEALTHCHECK --interval=15s --timeout=5s --start-period=5s --retries=3 \
  CMD ["setup-planner", "health", "--server", "127.0.0.1:50051", "--timeout", "3"]
# Docker sends SIGTERM on stop: the server turns NOT_SERVING, drains for the grace period
# (keep it below the stop timeout) and exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["setup-planner-server"]
CMD ["--listen", "0.0.0.0:50051", "--shutdown-grace-seconds", "20"]
