# vsplan in two containers: the server (planning and executions) and a
# simulated robot (vsplan-robot --sim on a public scenario), on one network
# "cell" with Cyclone DDS unicast between them (deploy/cyclonedds-compose.xml:
# the server as the one peer, by its service name; no multicast, which
# container networks rarely forward).
#
#   podman build -f deploy/Dockerfile -t vsplan .         # from the repository root
#   podman-compose -f deploy/compose.yaml up -d           # or: docker compose -f ...
#   build/clients/vsplan synth tests/data/scenarios/pinhole-dice-obstacle.json > request.json
#   curl -s -H 'Content-Type: application/json' --data-binary @request.json \
#        127.0.0.1:8080/v1/plans > plan.json                           # 201, certified
#   { printf '{"robot_id":"sim-robot","plan":'; cat plan.json; printf '}'; } \
#     | curl -s -H 'Content-Type: application/json' --data-binary @- 127.0.0.1:8080/v1/executions
#   curl -s 127.0.0.1:8080/v1/executions/ID                            # until "converged"
#   podman-compose -f deploy/compose.yaml down
#
# The image is the one of deploy/Dockerfile (VSPLAN_IMAGE overrides its name).
# The robot simulates the scenario's true camera; the request must be rendered
# from the same scenario file (the scenarios ship in the image under
# /usr/share/vsplan/scenarios). The server's port is published on the host's
# loopback only; put a TLS proxy in front of it for anything else. Descriptor
# and process limits are the engine's (Podman: containers.conf
# default_ulimits): a compose file cannot know the host's hard limits.
name: vsplan
services:
  server:
    image: ${VSPLAN_IMAGE:-localhost/vsplan:latest}
    command: ["--dds-config", "env", "--dds-domain", "0"]
    environment:
      VSPLAN_HOST: 0.0.0.0
      VSPLAN_PORT: "8080"
      CYCLONEDDS_URI: file:///etc/vsplan/cyclonedds-compose.xml
    ports: ["127.0.0.1:${VSPLAN_PORT:-8080}:8080"]
    volumes:
      - ./cyclonedds-compose.xml:/etc/vsplan/cyclonedds-compose.xml:ro,Z
    networks: [cell]
    read_only: true
    tmpfs: [/tmp]
    stop_signal: SIGTERM
    stop_grace_period: 30s
  robot:
    image: ${VSPLAN_IMAGE:-localhost/vsplan:latest}
    entrypoint: ["vsplan-robot"]
    command:
      - --sim
      - /usr/share/vsplan/scenarios/${VSPLAN_SCENARIO:-pinhole-dice-obstacle.json}
      - --robot-id
      - sim-robot
      - --domain-id
      - "0"
      - --ros-topic
      - none
    environment:
      CYCLONEDDS_URI: file:///etc/vsplan/cyclonedds-compose.xml
    volumes:
      - ./cyclonedds-compose.xml:/etc/vsplan/cyclonedds-compose.xml:ro,Z
    networks: [cell]
    read_only: true
    tmpfs: [/tmp]
    healthcheck:
      disable: true
    depends_on: [server]
networks:
  cell: {}
