#!/usr/bin/env bash
# bench.sh — railvibd's part of `make bench` (timing, never a test: it does
# not fail on slow numbers, it reports them).
#
#   1. GET /v1/jobs/{id} under 64 concurrent keep-alive connections
#      (tests/service/load.c): requests/s, p50, p99;
#   2. POST /v1/run of a small job under 64 connections (as many run at a
#      time as there are workers; the others wait for a slot);
#   3. job throughput on a batch of pass-by jobs (about a second of CPU
#      each): --workers 1 and --workers 2 at one thread per job (how the
#      workers scale), and one worker with the job using every CPU (the
#      default for one worker) against the same batch through the CLI one
#      after another (which also uses every CPU): the service's overhead in
#      wall and CPU time;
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
    # the 64 load connections all come from 127.0.0.1: no per-address limit
    "$RAILVIBD" --open --listen 127.0.0.1:0 --data "$tmp/data" --rate 0 --no-cache --grace 0 \
        --max-connections-per-address 0 "$@" >"$tmp/log" 2>&1 &
    pid=$!
    port=""
    for _ in $(seq 400); do
        port=$(sed -n 's/.*listening on http:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/log")
        [ -n "$port" ] && return
        sleep 0.05
    done
    echo "railvibd did not start:"
    cat "$tmp/log"
    exit 1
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
# a pass-by job of about half a second of CPU: twenty Mk3 coaches (80 wheelsets) over FRA
# class 4 roughness on the lighter track on a Winkler foundation, bands 1-100 Hz
# (the wheel-rail forces)
kind=passby
src=$tmp/passby.json
coaches=$(printf '{"preset":"mk3_coach"},%.0s' $(seq 20))
printf '{"kind":"passby","site":{"ground":{"type":"winkler","stiffness":5e7,"loss_factor":0.1},"track":%s},"train":{"vehicles":[%s]},"speed":40,"roughness":{"preset":"fra_class_4"}}\n' \
    "$(cat examples/tracks/lighter_table_1_8.json)" "${coaches%,}" >"$src"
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
TIMEFORMAT='%3U %3S'
cli_cpu=$({ time (for f in "${batch[@]}"; do RAILVIB_CACHE=off "$RAILVIB" run "$f" >/dev/null 2>&1; done); } 2>&1 |
    awk '{ print $1 + $2 }')
cli=$(echo "$(date +%s.%N) - $t0" | bc)
ticks() { awk '{ print $14 + $15 + $16 + $17 }' "/proc/$pid/stat"; } # with the job processes it waited for

# seconds since the epoch of an RFC 3339 time
epoch() { date -d "$1" +%s.%N; }

declare -A took busy cpu
# configurations: WORKERS:THREADS_PER_JOB (0: the default, the CPUs shared out)
for conf in 1:1 2:1 1:0; do
    w=${conf%:*}
    start --workers "$w" --job-threads "${conf#*:}"
    t_before=$(ticks)
    for f in "${batch[@]}"; do
        curl -s -o /dev/null -X POST --data-binary "@$f" "http://127.0.0.1:$port/v1/jobs"
    done
    # poll rarely: on a small machine the poller's own processes would steal the workers' CPU
    while :; do
        sleep 0.5
        curl -s "http://127.0.0.1:$port/v1/jobs?limit=100" >"$tmp/list.json"
        n=$(grep -o '"status":"\(successful\|failed\)"' "$tmp/list.json" | wc -l)
        [ "$n" -ge "$NJOBS" ] && break
    done
    cpu[$conf]=$(echo "($(ticks) - $t_before) / $(getconf CLK_TCK)" | bc -l)
    failed_n=$(grep -o '"status":"failed"' "$tmp/list.json" | wc -l)
    [ "$failed_n" -gt 0 ] && echo "   ($failed_n of the jobs failed)"
    # the batch as the server saw it: first accepted to last finished, and the
    # time the workers spent on the jobs (started to finished, summed)
    first=""
    last=""
    sum=0
    while read -r c s f; do
        c=$(epoch "$c")
        s=$(epoch "$s")
        f=$(epoch "$f")
        [ -z "$first" ] || [ "$(echo "$c < $first" | bc)" = 1 ] && first=$c
        [ -z "$last" ] || [ "$(echo "$f > $last" | bc)" = 1 ] && last=$f
        sum=$(echo "$sum + $f - $s" | bc)
    done < <(grep -o '"created":"[^"]*","started":"[^"]*","finished":"[^"]*"' "$tmp/list.json" |
        sed 's/"created":"\([^"]*\)","started":"\([^"]*\)","finished":"\([^"]*\)"/\1 \2 \3/')
    took[$conf]=$(echo "$last - $first" | bc)
    busy[$conf]=$sum
    echo "   daemon memory after the batch, $w worker(s), threads per job ${conf#*:} (0: default): $(rss)"
    stop
done
echo "-- $NJOBS $kind jobs (times as the server recorded them):"
line() { # CONF LABEL
    printf '   %-34s %6.2f s (%.2f jobs/s; %.2f s per job in the worker)\n' "$2" "${took[$1]}" \
        "$(echo "$NJOBS / ${took[$1]}" | bc -l)" "$(echo "${busy[$1]} / $NJOBS" | bc -l)"
}
printf '   %-34s %6.2f s (%.2f s per job, process start included)\n' "CLI, one after another:" "$cli" \
    "$(echo "$cli / $NJOBS" | bc -l)"
line 1:1 "railvibd, 1 worker, 1 thread/job:"
line 2:1 "railvibd, 2 workers, 1 thread/job:"
line 1:0 "railvibd, 1 worker, all CPUs/job:"
printf '   CPU time (user + system): CLI %.2f s; railvibd 1x1 %.2f s, 2x1 %.2f s, 1xall %.2f s\n' \
    "$cli_cpu" "${cpu[1:1]}" "${cpu[2:1]}" "${cpu[1:0]}"
printf '   2 workers / 1 worker at 1 thread per job: %.2fx (target >= 1.8 with 2 idle CPUs)\n' \
    "$(echo "${took[1:1]} / ${took[2:1]}" | bc -l)"
printf '   service overhead, 1 worker (all CPUs) vs CLI: wall %+.1f %%, CPU %+.1f %% (target < 5 %% for jobs over 1 s)\n' \
    "$(echo "100 * (${took[1:0]} - $cli) / $cli" | bc -l)" "$(echo "100 * (${cpu[1:0]} - $cli_cpu) / $cli_cpu" | bc -l)"
