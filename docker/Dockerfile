# docker/Dockerfile — railvibd, the prediction service, on Debian 12.
#
# Build from the repository root (the context must be the whole tree):
#   docker build -f docker/Dockerfile -t railvib .
#   docker run --rm -p 8080:8080 -v railvib-data:/var/lib/railvib railvib
#   docker run --rm -v railvib-data:/var/lib/railvib railvib keys create alice
#   docker run --rm -i --entrypoint railvib railvib run - < examples/greens_softer_table_1_7.json
#
# Stage 1 installs the build's Debian packages with `make deps` (the Makefile's
# DEB_PACKAGES: the same list, the same command CI runs; it includes what only
# the tests use, such as chromium, which stays in this stage) and builds with
# make.
# Stage 2 keeps the run-time libraries, the two binaries and the files the
# service serves (examples/ for /v1/presets, openapi.yaml, schemas/, web/), and
# runs railvibd as an unprivileged user. /var/lib/railvib is the data
# directory: jobs.db (jobs and API keys) and cache.db (the Green's-function
# tables, rebuildable). Keys are made with `railvibd keys create NAME` against
# the same volume; without any key every /v1/jobs request is refused (401).
# With RAILVIBD_STORE=postgresql://... the jobs and keys live in PostgreSQL
# instead and /var/lib/railvib keeps only the local table cache
# (docker/compose.yaml, docker/k8s/).

FROM debian:12 AS build
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends make \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN make deps \
 && rm -rf /var/lib/apt/lists/* \
 && make clean \
 && make -j"$(nproc)" all

FROM debian:12
ARG DEBIAN_FRONTEND=noninteractive
# the shared libraries bin/railvib and bin/railvibd link (the run-time halves
# of DEB_PACKAGES), and curl for the health check
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
        libcjson1 libfftw3-double3 liblapacke libopenblas0 libsqlite3-0 libmicrohttpd12 libpq5 curl \
 && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 railvib \
 && useradd --system --uid 10001 --gid railvib --home-dir /var/lib/railvib \
        --shell /usr/sbin/nologin railvib \
 && mkdir -p /var/lib/railvib \
 && chown railvib:railvib /var/lib/railvib
COPY --from=build /src/bin/railvib /src/bin/railvibd /usr/local/bin/
COPY --from=build /src/examples /usr/share/railvib/examples
COPY --from=build /src/schemas /usr/share/railvib/schemas
COPY --from=build /src/web /usr/share/railvib/web
COPY --from=build /src/openapi.yaml /usr/share/railvib/openapi.yaml
# railvibd reads every option from the environment too (RAILVIBD_<OPTION>);
# it must listen on all interfaces inside the container to be published.
# OpenBLAS threads off: the worker threads are the parallelism (STYLE.md).
ENV RAILVIBD_LISTEN=0.0.0.0:8080 \
    RAILVIBD_DATA=/var/lib/railvib \
    RAILVIBD_ROOT=/usr/share/railvib \
    RAILVIBD_WEB=/usr/share/railvib/web \
    OPENBLAS_NUM_THREADS=1
USER railvib
WORKDIR /var/lib/railvib
VOLUME /var/lib/railvib
EXPOSE 8080
# SIGTERM (docker stop) lets running jobs finish or go back to the queue
# within the grace period (--grace, 30 s by default): give docker stop longer
# than that, e.g. `docker stop -t 40` (compose.yaml sets stop_grace_period).
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["railvibd"]
