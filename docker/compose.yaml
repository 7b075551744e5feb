# Local run of the service with TLS and tokens (docs/DEPLOY.md, "TLS and client authentication"):
#   docker/secrets/ holds server.crt, server.key and tokens (made as DEPLOY.md shows), then
#   docker compose -f docker/compose.yaml up --build
# Clients then use
#   setup-planner plan PART.stl --server localhost:50051 --tls-ca ca.crt --token-file my.token
services:
  setup-planner:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: setup-planner:dev
    # 0.0.0.0 on purpose: the container's loopback is its own; the published port below decides
    # who reaches it. TLS from the secrets (reloaded when they change), a token for every planner
    # call, and health in plaintext on the container's own loopback for the healthcheck.
    command: ["--listen", "0.0.0.0:50051", "--tls-cert", "/run/secrets/server.crt",
              "--tls-key", "/run/secrets/server.key", "--auth-tokens", "/run/secrets/tokens",
              "--probe-listen", "127.0.0.1:50052", "--max-message-mb", "64", "--max-concurrent", "8",
              "--max-concurrent-per-client", "4", "--max-faces", "5000000",
              "--shutdown-grace-seconds", "20"]
    secrets: [server.crt, server.key, tokens]
    ports:
      - "127.0.0.1:50051:50051"
    healthcheck:
      test: ["CMD", "setup-planner", "health", "--server", "127.0.0.1:50052", "--timeout", "3"]
      interval: 15s
      timeout: 5s
      start_period: 5s
      retries: 3
    # Stop waits for the drain.
    stop_grace_period: 30s
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    deploy:
      resources:
        limits:
          cpus: "2"
          memory: 4g
    restart: unless-stopped
secrets:
  server.crt:
    file: secrets/server.crt
  server.key:
    file: secrets/server.key
  tokens:
    file: secrets/tokens
