# The three replicas of deploy/k8s on one machine, with a container engine (docker compose, podman-compose):
#   scripts/container-image                      # builds quadify:latest
#   docker compose -f deploy/compose.yaml up -d
#   quadify convert part.msh -o part.vtk --server ipv4:127.0.0.1:50051,127.0.0.1:50052,127.0.0.1:50053
# Same image, flags, user, read-only root and limits as deploy/k8s/deployment.yaml (tests/deploy checks both).
x-quadify: &quadify
  image: quadify:latest
  user: "65534:65534"
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  entrypoint: ["/usr/local/bin/quadify-server"]
  command:
    - --listen=0.0.0.0:50051
    - --threads=2
    - --core-threads=1
    - --max-triangles=1000000
    - --max-queue=2
    - --max-inflight-triangles=4000000
    - --max-connection-age=300
    - --max-connection-age-grace=150
    - --prefault-mb=256
    - --log-level=info
  cpus: 2
  mem_limit: 1g
  stop_signal: SIGTERM
  stop_grace_period: 180s
  restart: unless-stopped
  healthcheck:
    test: ["CMD", "/usr/local/bin/quadify", "health", "--server", "127.0.0.1:50051", "--timeout", "4"]
    interval: 10s
    timeout: 5s
    retries: 3

services:
  quadify-1:
    <<: *quadify
    ports: ["127.0.0.1:50051:50051"]
  quadify-2:
    <<: *quadify
    ports: ["127.0.0.1:50052:50051"]
  quadify-3:
    <<: *quadify
    ports: ["127.0.0.1:50053:50051"]
