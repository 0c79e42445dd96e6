# The navint demo with DDS-Security on: authentication, access control and encryption on every topic.
#   docker-compose -f deploy/docker-compose.secure.yml up      (or docker compose -f … up)
# then open http://localhost:8080/ for the live map. `docker-compose … down -v` stops it and deletes
# the certificates.
# The services of deploy/compose.services.yml, as in deploy/docker-compose.yml, with two changes:
# - a one-shot `certs` container runs deploy/security/make_certs.sh into the volume `certs` (a CA,
#   an identity per role, signed governance and permissions) and deletes the CA's key, so no further
#   identity can be made; every service starts once the files are there and reads them read-only;
# - discovery by multicast on the demo's network, not through `navint discovery`: Fast DDS 2.9.1's
#   secured clients do not match a secured discovery server (deploy/README.md, "DDS-Security").
# A demo on one host: every container sees every role's key in the volume. On real hosts, give each
# host only ca.pem, governance.p7s and its own role's directory (deploy/README.md).
version: "2.4"

x-secured: &secured
  environment:
    NAVINT_SECURITY_DIR: /certs
    NAVINT_DISCOVERY_SERVER: ""
  # Waits for the certificates (certs writes `ready` last), then runs the service's own command.
  entrypoint: ["sh", "-c", "until [ -f /certs/ready ]; do sleep 0.2; done; exec \"$$@\"", "--"]
  volumes: ["certs:/certs:ro"]
  depends_on: [certs]
  networks: [navint]

services:
  certs:
    extends: {file: compose.services.yml, service: simulator}  # the image and its build; its own command
    restart: "no"
    command: >-
      sh -c '[ -f /certs/ready ] || { deploy/security/make_certs.sh /tmp/certs > /dev/null
      && rm -f /tmp/certs/ca.key /tmp/certs/ca.srl && cp -a /tmp/certs/. /certs/ && touch /certs/ready; }'
    volumes: ["certs:/certs"]
    networks: [navint]

  simulator:
    extends: {file: compose.services.yml, service: simulator}
    <<: *secured
  controller:
    extends: {file: compose.services.yml, service: controller}
    <<: *secured
  visibility:
    extends: {file: compose.services.yml, service: visibility}
    <<: *secured
  recognizer:
    extends: {file: compose.services.yml, service: recognizer}
    <<: *secured
  planner:
    extends: {file: compose.services.yml, service: planner}
    <<: *secured
  viewer:
    extends: {file: compose.services.yml, service: viewer}
    <<: *secured

volumes:
  certs:

networks:
  navint:
    ipam:
      config:
        - subnet: 198.19.43.0/24
