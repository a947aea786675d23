# docker/compose.yaml — railvibd as a long-running service.
#
#   docker compose -f docker/compose.yaml up -d --build
#   docker compose -f docker/compose.yaml run --rm railvibd keys create alice   # prints the key once
#   curl -H "Authorization: Bearer KEY" -H "Content-Type: application/json" \
#        --data-binary @examples/greens_softer_table_1_7.json http://127.0.0.1:8080/v1/jobs
#
# The named volume keeps /var/lib/railvib (jobs.db: jobs and API keys;
# cache.db: the Green's-function tables) across restarts and rebuilds. The
# port is published on the host's loopback only: put a TLS-terminating proxy in
# front of it before opening it to a network (the API keys are bearer tokens).
services:
  railvibd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: railvib:0.1.0
    restart: unless-stopped
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - railvib-data:/var/lib/railvib
    environment:
      # single-user box: uncomment to need no API keys
      # RAILVIBD_OPEN: "1"
      # RAILVIBD_WORKERS: "2"
      # RAILVIBD_CORS_ORIGIN: "https://vibration.example.org"
      RAILVIBD_GRACE: "30"
    # longer than RAILVIBD_GRACE, so running jobs may finish or go back to the queue
    stop_grace_period: 40s

volumes:
  railvib-data:
