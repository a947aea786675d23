#!/usr/bin/env bash
# bench_pg.sh — the PostgreSQL job store against SQLite (part of `make
# bench`; timing, never a test: it reports, it does not fail on slow numbers).
#
#   1. queue throughput and the store's cost per job: BENCH_PG_QUEUE jobs
#      that compute almost nothing (greens variants, run inside the worker
#      thread, --job-isolation thread) submitted through one --role api
#      process (submissions/s over one keep-alive connection), then drained
#      by one --role worker process of one thread: jobs/s, and ms per job —
#      claim, progress, finish and the wake-up, i.e. the store's overhead;
#   2. 1 -> 2 -> 3 worker processes (one thread each, a job process per job as
#      in production) draining the same batch of BENCH_PG_JOBS dispersion
#      jobs (about 0.25 s of CPU each), on each store.
#
# SQLite: the API and worker processes share one --data folder (jobs.db; one
# machine). PostgreSQL: each its own --data, one database (a server of
# tests/service/pg.sh on this machine with fsync and synchronous_commit on,
# PostgreSQL's defaults; "PG, async": the same with synchronous_commit off
# for railvibd's connections, set in the URL). The table cache is off. On a small shared machine
# the figures move with the load: the load average is printed first.
#
# Environment: RAILVIBD, RAILVIB (binaries), BENCH_PG_QUEUE (default 400),
# BENCH_PG_JOBS (default 24).
set -u
cd "$(dirname "$0")/../.."
: "${RAILVIBD:=bin/railvibd}"
NQUEUE=${BENCH_PG_QUEUE:-400}
NJOBS=${BENCH_PG_JOBS:-24}
export RAILVIB_CACHE=off
unset RAILVIBD_STORE

tmp=$(mktemp -d)
procs=()
. tests/service/pg.sh
trap 'for p in "${procs[@]}"; do kill -9 "$p" 2>/dev/null; done; pg_stop; rm -rf "$tmp"' EXIT

if ! PG_FSYNC=on pg_start >"$tmp/pg.log" 2>&1; then
    echo "bench_pg: no PostgreSQL server ($(tail -n 1 "$tmp/pg.log")): skipped"
    exit 0
fi

echo "railvibd job store: PostgreSQL $("$PG_BIN/postgres" --version | awk '{ print $3 }') against SQLite, $(nproc) CPUs; load $(cut -d' ' -f1-3 /proc/loadavg)"

# api STORE DATA — a --role api process (open: no keys); sets API (its base URL)
api() {
    local log=$tmp/api.$RANDOM.log
    mkdir -p "$2"
    "$RAILVIBD" --open --role api --listen 127.0.0.1:0 --data "$2" ${1:+--store "$1"} --rate 0 \
        --queue-max 0 --per-key-queued-max 0 --max-connections-per-address 0 >"$log" 2>&1 &
    procs+=($!)
    API_PID=$!
    local port=""
    for _ in $(seq 200); do
        port=$(sed -n 's/.*listening on http:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$log")
        [ -n "$port" ] && break
        sleep 0.05
    done
    API=http://127.0.0.1:$port
}

# workers STORE DATA N ARGS... — N --role worker processes; WPIDS
workers() {
    local store=$1 data=$2 n=$3 i
    shift 3
    WPIDS=()
    for i in $(seq "$n"); do
        local d=$data
        [ -n "$store" ] && d=$data/w$i # PostgreSQL: a folder per "machine"
        mkdir -p "$d"
        "$RAILVIBD" --role worker --workers 1 --job-threads 1 --data "$d" ${store:+--store "$store"} \
            --grace 0 "$@" >"$tmp/worker.$i.log" 2>&1 &
        WPIDS+=($!)
        procs+=($!)
    done
}

stop_all() {
    for p in "$@"; do kill "$p" 2>/dev/null; done
    for p in "$@"; do wait "$p" 2>/dev/null; done
}

# submit FILE_PREFIX N — N documents through one keep-alive connection; prints
# the submissions per second
submit() {
    python3 - "$API" "$1" "$2" <<'EOF'
import http.client, sys, time, urllib.parse
base, prefix, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
u = urllib.parse.urlparse(base)
c = http.client.HTTPConnection(u.hostname, u.port)
docs = [open(f"{prefix}{i}.json", "rb").read() for i in range(n)]
t = time.monotonic()
for d in docs:
    c.request("POST", "/v1/jobs", d, {"Content-Type": "application/json"})
    r = c.getresponse()
    r.read()
    if r.status not in (201, 202):
        sys.exit(f"submission answered {r.status}")
print(f"{n / (time.monotonic() - t):.0f}")
EOF
}

# drained — waits until nothing is queued or running (GET /healthz, every 20 ms)
drained() {
    python3 - "$API" <<'EOF'
import http.client, json, sys, time, urllib.parse
u = urllib.parse.urlparse(sys.argv[1])
c = http.client.HTTPConnection(u.hostname, u.port)
t = time.monotonic()
while time.monotonic() - t < 600:
    c.request("GET", "/healthz")
    h = json.loads(c.getresponse().read())
    if h["queued"] == 0 and h["running"] == 0:
        break
    time.sleep(0.02)
EOF
}

now() { date +%s.%N; }

# the documents
for i in $(seq 0 $((NQUEUE - 1))); do
    sed "0,/\"notes\": *\"/s//\"notes\": \"queue $i /" examples/greens_softer_table_1_7.json >"$tmp/q$i.json"
done
for i in $(seq 0 $((NJOBS - 1))); do
    sed "0,/\"notes\": *\"/s//\"notes\": \"batch $i /" examples/dispersion_softer_table_1_7.json >"$tmp/b$i.json"
done

declare -A RESULT
for store in sqlite pg pg_async; do
    url=""
    [ "$store" = pg ] && url=$PG_URL
    # commits that do not wait for the WAL's fsync (per connection, from the
    # URL): durable like SQLite's synchronous=NORMAL (a crash of the machine
    # may lose the last transactions, never corrupt)
    [ "$store" = pg_async ] && url="$PG_URL?options=-c%20synchronous_commit%3Doff"
    # ---- 1: the queue ----
    rm -rf "$tmp/data"
    [ -n "$url" ] && pg_sql "drop table if exists railvibd_jobs, railvibd_keys, railvibd_meta, railvibd_tables, railvibd_schema" >/dev/null
    api "$url" "$tmp/data"
    rate=$(submit "$tmp/q" "$NQUEUE")
    t=$(now)
    workers "$url" "$tmp/data" 1 --job-isolation thread
    drained
    dt=$(echo "$(now) - $t" | bc -l)
    stop_all "${WPIDS[@]}" "$API_PID"
    RESULT[$store.submit]=$rate
    RESULT[$store.queue]=$(printf '%.0f jobs/s, %.2f ms per job' "$(echo "$NQUEUE / $dt" | bc -l)" \
        "$(echo "1000 * $dt / $NQUEUE" | bc -l)")
    # ---- 2: 1, 2, 3 worker processes ----
    for n in 1 2 3; do
        rm -rf "$tmp/data"
        [ -n "$url" ] && pg_sql "delete from railvibd_jobs" >/dev/null
        api "$url" "$tmp/data"
        submit "$tmp/b" "$NJOBS" >/dev/null
        t=$(now)
        workers "$url" "$tmp/data" "$n"
        drained
        RESULT[$store.$n]=$(echo "$(now) - $t" | bc -l)
        stop_all "${WPIDS[@]}" "$API_PID"
    done
done

echo "-- queue: $NQUEUE greens jobs (in-thread, ~0 compute), one API process, one worker process of one thread"
printf '   %-11s submissions %5s/s (one connection)   drained: %s\n' SQLite "${RESULT[sqlite.submit]}" "${RESULT[sqlite.queue]}"
printf '   %-11s submissions %5s/s (one connection)   drained: %s\n' PostgreSQL "${RESULT[pg.submit]}" "${RESULT[pg.queue]}"
printf '   %-11s submissions %5s/s (one connection)   drained: %s\n' "PG, async" "${RESULT[pg_async.submit]}" "${RESULT[pg_async.queue]}"
echo "-- $NJOBS dispersion jobs (~0.25 s CPU each, a job process each) drained by 1 -> 2 -> 3 worker processes ($(nproc) CPUs)"
for store in sqlite pg pg_async; do
    label=SQLite
    [ "$store" = pg ] && label=PostgreSQL
    [ "$store" = pg_async ] && label="PG, async"
    printf '   %-11s 1: %6.2f s   2: %6.2f s (%.2fx)   3: %6.2f s (%.2fx)\n' "$label" "${RESULT[$store.1]}" \
        "${RESULT[$store.2]}" "$(echo "${RESULT[$store.1]} / ${RESULT[$store.2]}" | bc -l)" \
        "${RESULT[$store.3]}" "$(echo "${RESULT[$store.1]} / ${RESULT[$store.3]}" | bc -l)"
done
