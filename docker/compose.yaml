# docker/compose.yaml — railvibd for a team: PostgreSQL as the shared job
# store and queue, API processes in front of it, worker processes behind it.
#
#   echo "RAILVIB_PG_PASSWORD=$(openssl rand -hex 16)" > docker/.env
#   docker compose -f docker/compose.yaml up -d --build --scale worker=3
#   docker compose -f docker/compose.yaml run --rm api keys create alice   # prints the key once
#   curl -H "Authorization: Bearer KEY" -H "Content-Type: application/json" \
#        --data-binary @examples/greens_softer_table_1_7.json http://127.0.0.1:8080/v1/jobs
#
# postgres   the database: jobs, results, API keys (hashed), leases, and the
#            shared level of the Green's-function table cache; its volume is
#            the only state that matters (back it up like any database)
# api        --role api: validates, queues, answers; stateless — run more
#            behind a load balancer (each its own --rate bucket, docs/service.md)
# worker     runs the jobs; --scale worker=N. Each has its own volume for its
#            local table cache (cache.db, rebuildable); a site's table built by
#            one worker is read by the others from the database. Sizing: workers
#            per machine x RAILVIBD_JOB_THREADS ~ the machine's cores.
#            The workers run --role all only so that the image's health check
#            (GET /healthz, which checks the store) has something to ask; no
#            port of theirs is published, the API is the api service's.
#
# The schema is created and migrated by railvibd itself at start (an upgrade
# is a restart). The api port is published on the host's loopback only: put a
# TLS-terminating proxy in front of it before opening it to a network (the API
# keys are bearer tokens).
#
# Single machine, no PostgreSQL: `docker run -p 127.0.0.1:8080:8080 -v
# railvib-data:/var/lib/railvib railvib:0.1.0` (jobs.db and cache.db in the volume).
x-railvibd: &railvibd
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: railvib:0.1.0
  restart: unless-stopped
  depends_on:
    postgres:
      condition: service_healthy
  # longer than RAILVIBD_GRACE, so running jobs may finish or go back to the queue
  stop_grace_period: 40s

services:
  postgres:
    image: postgres:15
    restart: unless-stopped
    environment:
      POSTGRES_USER: railvib
      POSTGRES_DB: railvib
      POSTGRES_PASSWORD: ${RAILVIB_PG_PASSWORD:?set RAILVIB_PG_PASSWORD in docker/.env}
    volumes:
      - railvib-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "railvib", "-d", "railvib"]
      interval: 5s
      timeout: 3s
      retries: 10

  api:
    <<: *railvibd
    command: ["--role", "api"]
    ports:
      - "127.0.0.1:8080:8080"
    environment:
      RAILVIBD_STORE: postgresql://railvib:${RAILVIB_PG_PASSWORD}@postgres:5432/railvib
      RAILVIBD_GRACE: "30"
      # RAILVIBD_CORS_ORIGIN: "https://vibration.example.org"

  worker:
    <<: *railvibd
    command: ["--role", "all"]
    volumes:
      - /var/lib/railvib # an anonymous volume each: the local table cache
    environment:
      RAILVIBD_STORE: postgresql://railvib:${RAILVIB_PG_PASSWORD}@postgres:5432/railvib
      RAILVIBD_WORKERS: "2"
      RAILVIBD_JOB_THREADS: "1"
      RAILVIBD_GRACE: "30"
      RAILVIBD_LEASE: "10"

volumes:
  railvib-pg:
