# The navint demo, one container per service on one network, discovery through a discovery server:
#   docker compose -f deploy/docker-compose.yml up      (or docker-compose -f … up)
# then open http://localhost:8080/ for the live map. `docker compose … down` stops it.
# Every container runs the same image (deploy/Dockerfile, built from the repository root).
# NAVINT_SCENARIO picks the scenario (default: the harbour); the simulator restarts it when it ends.
version: "2.4"

x-navint: &navint
  image: navint:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  environment:
    NAVINT_DISCOVERY_SERVER: 198.19.42.2:11811
    NAVINT_LOG_LEVEL: info
  depends_on: [discovery]
  networks: [navint]
  init: true

services:
  discovery:
    <<: *navint
    depends_on: []
    command: navint discovery --id 0 --listen 198.19.42.2:11811
    networks:
      navint:
        ipv4_address: 198.19.42.2

  simulator:
    <<: *navint
    command: >-
      sh -c 'exec navint-simulator scenarios/${NAVINT_SCENARIO:-harbour}.json --mode realtime
      --wait-for-controller --wait-for-readers 4'
    restart: unless-stopped

  controller:
    <<: *navint
    command: sh -c 'exec navint-controller scenarios/${NAVINT_SCENARIO:-harbour}.json'

  visibility:
    <<: *navint
    command: navint-visibility

  recognizer:
    <<: *navint
    command: navint-recognizer --backend cpu

  planner:
    <<: *navint
    command: navint-planner

  viewer:
    <<: *navint
    command: navint view --bind 0.0.0.0 --port 8080
    ports: ["${NAVINT_VIEW_PORT:-8080}:8080"]

networks:
  navint:
    ipam:
      config:
        - subnet: 198.19.42.0/24
