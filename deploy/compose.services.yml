# The services of the navint demo, shared by deploy/docker-compose.yml (discovery through a discovery
# server) and deploy/docker-compose.secure.yml (DDS-Security on): each of those extends these and
# adds how the services find each other. Not a demo by itself: run one of those two files.
version: "2.4"

x-navint: &navint
  image: navint:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  environment:
    NAVINT_LOG_LEVEL: info
  init: true
  # Every navint participant writes a 16 MB shared-memory segment into /dev/shm, and one keeps a
  # departed peer's segment of its container mapped until it sees the peer gone: docker's 64 MB held
  # the viewer and two sniffers run one after the other in its container, not a third (which then
  # went without shared memory; before navint checked, it died of SIGBUS).
  shm_size: "256m"

services:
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
