# Two handeyed on one PostgreSQL database (README "Several daemons"), from the repository root:
#   cp deploy/handeyed.example.json handeyed.json   # set the tokens (the daemons listen on 0.0.0.0)
#   chmod 0640 handeyed.json && sudo chgrp 10001 handeyed.json
#   HANDEYE_PG_PASSWORD=$(openssl rand -hex 16) docker compose -f deploy/compose.postgres.yml up -d
# handeyed-a answers on 127.0.0.1:8081, handeyed-b on 127.0.0.1:8082; put a load balancer in front
# (any of the two serves any request: sessions, pairs and solves live in PostgreSQL). Background
# solves are claimed through the database, so each session is solved by one daemon at a time, and
# a daemon that dies leaves its sessions to the other within the claim's lease (30 s).
# Backups: docker compose -f deploy/compose.postgres.yml exec postgres \
#   pg_dump -U handeye --format=custom handeye > handeye-$(date +%F).dump
name: handeye

x-handeyed: &handeyed
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: handeye
  restart: unless-stopped
  depends_on:
    postgres:
      condition: service_healthy
  environment:
    # The password comes from the environment of `docker compose`, never from a file in the image.
    HANDEYE_DB: postgresql://handeye:${HANDEYE_PG_PASSWORD:?set HANDEYE_PG_PASSWORD}@postgres:5432/handeye
  volumes:
    - ../handeyed.json:/etc/handeye/handeyed.json:ro

services:
  postgres:
    image: postgres:15
    restart: unless-stopped
    environment:
      POSTGRES_USER: handeye
      POSTGRES_DB: handeye
      POSTGRES_PASSWORD: ${HANDEYE_PG_PASSWORD:?set HANDEYE_PG_PASSWORD}
    volumes:
      - handeye-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "handeye", "-d", "handeye"]
      interval: 5s
      timeout: 5s
      retries: 10

  handeyed-a:
    <<: *handeyed
    ports:
      - "127.0.0.1:8081:8080"

  handeyed-b:
    <<: *handeyed
    ports:
      - "127.0.0.1:8082:8080"

volumes:
  handeye-postgres:
