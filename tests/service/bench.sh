#!/usr/bin/env bash
# bench.sh — railvibd's part of `make bench` (timing, never a test: it does
# not fail on slow numbers, it reports them).
#
#   1. GET /v1/jobs/{id} under 64 concurrent keep-alive connections
#      (tests/service/load.c): requests/s, p50, p99;
#   2. POST /v1/run of a small job under 64 connections (as many run at a
#      time as there are workers; the others wait for a slot);
#   3. job throughput on a batch of jobs with --workers 1 and --workers 2
#      (pass-by jobs when examples/passby*.json exists, else fixed-point
#      spectra of the Ledsgard X2000 example at distinct speeds), and the
#      same batch through the CLI one after another: the service's overhead;
#   4. the daemon's resident memory after each load (VmHWM: the peak).
#
# The table cache is off (--no-cache, RAILVIB_CACHE=off) so every job
# computes: the cache would turn a repeated site into milliseconds.
#
# Environment: RAILVIBD, RAILVIB, LOAD (binaries), BENCH_SECONDS (per load
# run, default 5), BENCH_JOBS (batch size, default 8).
set -u
cd "$(dirname "$0")/../.."
: "${RAILVIBD:=bin/railvibd}"
: "${RAILVIB:=bin/railvib}"
: "${LOAD:=build/tools/load}"
SECONDS_PER=${BENCH_SECONDS:-5}
NJOBS=${BENCH_JOBS:-8}

tmp=$(mktemp -d)
pid=""
trap '[ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT

start() { # ARGS... — sets pid, port
    rm -rf "$tmp/data"
    mkdir -p "$tmp/data"
    : >"$tmp/log"
    "$RAILVIBD" --open --listen 127.0.0.1:0 --data "$tmp/data" --rate 0 --no-cache --grace 0 "$@" \
        >"$tmp/log" 2>&1 &
    pid=$!
    port=""
    for _ in $(seq 200); do
        port=$(sed -n 's/.*listening on http:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/log")
        [ -n "$port" ] && break
        sleep 0.05
    done
}
stop() {
    kill "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    pid=""
}
rss() { awk '/^VmRSS|^VmHWM/ { printf "%s %d MiB  ", $1, $2 / 1024 }' "/proc/$pid/status"; echo; }

echo "railvibd benchmark on $(nproc) CPUs ($(uname -m)); load $(cut -d' ' -f1-3 /proc/loadavg)"

# ---- 1 and 2: requests under 64 connections ----
start --workers 2
curl -s -X POST --data-binary @examples/greens_softer_table_1_7.json "http://127.0.0.1:$port/v1/jobs" \
    >"$tmp/job.json"
id=$(sed 's/.*"id":"\([0-9a-f]*\)".*/\1/' "$tmp/job.json")
sleep 1
echo "-- GET /v1/jobs/{id}, 64 connections, ${SECONDS_PER} s:"
echo "   $("$LOAD" 127.0.0.1 "$port" 64 "$SECONDS_PER" GET "/v1/jobs/$id")"
echo "   daemon memory: $(rss)"
echo "-- POST /v1/run (track_dispersion, $(wc -c <examples/track_dispersion_lighter.json) bytes), 64 connections, ${SECONDS_PER} s, 2 workers:"
echo "   $("$LOAD" 127.0.0.1 "$port" 64 "$SECONDS_PER" POST /v1/run examples/track_dispersion_lighter.json)"
echo "   daemon memory: $(rss)"
stop

# ---- 3: job throughput, 1 and 2 workers, and the CLI ----
batch=()
for f in examples/passby*.json; do [ -f "$f" ] && batch+=("$f"); done
if [ "${#batch[@]}" -gt 0 ]; then
    kind=passby
    src=${batch[0]}
else
    kind=fixed_point_spectra
    src=examples/fixed_point_spectra_ledsgard_x2000_200kmh.json
fi
batch=()
for i in $(seq "$NJOBS"); do
    # distinct notes make distinct requests (none is answered from the store)
    if grep -q '"notes"' "$src"; then
        sed "0,/\"notes\": *\"/s//\"notes\": \"bench $i /" "$src" >"$tmp/job$i.json"
    else
        sed "0,/\"kind\"/s//\"notes\": \"bench $i\", \"kind\"/" "$src" >"$tmp/job$i.json"
    fi
    batch+=("$tmp/job$i.json")
done

t0=$(date +%s.%N)
for f in "${batch[@]}"; do RAILVIB_CACHE=off "$RAILVIB" run "$f" >/dev/null 2>&1; done
cli=$(echo "$(date +%s.%N) - $t0" | bc)

declare -A took
for w in 1 2; do
    start --workers "$w"
    t0=$(date +%s.%N)
    for f in "${batch[@]}"; do
        curl -s -o /dev/null -X POST --data-binary "@$f" "http://127.0.0.1:$port/v1/jobs"
    done
    while :; do
        done_n=$(curl -s "http://127.0.0.1:$port/v1/jobs?status=successful&limit=1" |
            sed 's/.*"total":\([0-9]*\).*/\1/')
        failed_n=$(curl -s "http://127.0.0.1:$port/v1/jobs?status=failed&limit=1" |
            sed 's/.*"total":\([0-9]*\).*/\1/')
        [ $((done_n + failed_n)) -ge "$NJOBS" ] && break
        sleep 0.05
    done
    took[$w]=$(echo "$(date +%s.%N) - $t0" | bc)
    [ "$failed_n" -gt 0 ] && echo "   ($failed_n of the jobs failed)"
    echo "   daemon memory after the batch with $w worker(s): $(rss)"
    stop
done
echo "-- $NJOBS $kind jobs:"
printf '   CLI, one after another:  %6.2f s (%.2f s per job)\n' "$cli" "$(echo "$cli / $NJOBS" | bc -l)"
printf '   railvibd, 1 worker:       %6.2f s (%.2f jobs/s)\n' "${took[1]}" "$(echo "$NJOBS / ${took[1]}" | bc -l)"
printf '   railvibd, 2 workers:      %6.2f s (%.2f jobs/s)\n' "${took[2]}" "$(echo "$NJOBS / ${took[2]}" | bc -l)"
printf '   2 workers / 1 worker:     %.2fx (target >= 1.8 on 2 free CPUs)\n' "$(echo "${took[1]} / ${took[2]}" | bc -l)"
printf '   service overhead, 1 worker vs CLI: %+.1f %% (target < 5 %% for jobs over 1 s)\n' \
    "$(echo "100 * (${took[1]} - $cli) / $cli" | bc -l)"
