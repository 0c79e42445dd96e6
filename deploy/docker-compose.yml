# The navint demo, one container per service on one network, discovery through a discovery server:
#   docker compose -f deploy/docker-compose.yml up      (or docker-compose -f … up)
# then open http://localhost:8080/ for the live map. `docker compose … down` stops it.
# Every container runs the same image (deploy/Dockerfile, built from the repository root); the
# services are those of deploy/compose.services.yml. NAVINT_SCENARIO picks the scenario (default:
# the harbour); the simulator restarts it when it ends. The same demo secured:
# deploy/docker-compose.secure.yml.
version: "2.4"

x-client: &client
  environment:
    NAVINT_DISCOVERY_SERVER: 198.19.42.2:11811
  depends_on: [discovery]
  networks: [navint]

services:
  discovery:
    extends: {file: compose.services.yml, service: visibility}  # the image; its own command
    command: navint discovery --id 0 --listen 198.19.42.2:11811
    networks:
      navint:
        ipv4_address: 198.19.42.2

  simulator:
    extends: {file: compose.services.yml, service: simulator}
    <<: *client
  controller:
    extends: {file: compose.services.yml, service: controller}
    <<: *client
  visibility:
    extends: {file: compose.services.yml, service: visibility}
    <<: *client
  recognizer:
    extends: {file: compose.services.yml, service: recognizer}
    <<: *client
  planner:
    extends: {file: compose.services.yml, service: planner}
    <<: *client
  viewer:
    extends: {file: compose.services.yml, service: viewer}
    <<: *client

networks:
  navint:
    ipam:
      config:
        - subnet: 198.19.42.0/24
