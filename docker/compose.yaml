# Local run of the service (docs/DEPLOY.md):  docker compose -f docker/compose.yaml up --build
# Clients then use  setup-planner plan PART.stl --server 127.0.0.1:50051
services:
  setup-planner:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: setup-planner:dev
    command: ["--listen", "0.0.0.0:50051", "--max-message-mb", "64", "--max-concurrent", "8",
              "--max-faces", "5000000", "--shutdown-grace-seconds", "20"]
    ports:
      - "127.0.0.1:50051:50051"
    # The image's HEALTHCHECK (setup-planner health) applies; stop waits for the drain.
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
