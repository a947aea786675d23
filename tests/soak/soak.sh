#!/usr/bin/env bash
# soak.sh — railvibd under mixed load for SOAK_SECONDS (default 600) from three
# API keys on loopback (issue 7, docs/robustness.md): submissions of small real
# jobs (distinct ones, repeats that the store answers, longer ones cancelled at
# once), polls and job lists, each key pausing 0.1 s between requests (about one
# request a second per key with the shell client's own overhead). Then every
# job must reach a terminal state within two minutes, every successful result
# must equal the CLI's answer to the same document, no request may get a 5xx,
# and the daemon's peak RSS is reported (and must stay under SOAK_RSS_MB,
# default 1024). Prints throughput, latency percentiles per request class,
# peak RSS and the job states, then "N passed, N failed".
#
# SOAK_HOSTILE=1: the attacks of issue 16 run beside the load, against the
# same daemon, from a fourth key (tests/soak/hostile.sh, in rounds): the
# three keys' requests must still all be answered without a 5xx, every job
# end right, and the attacks meet their refusals (401, 413, 503 busy, 422,
# the header deadline). Every client here has the address 127.0.0.1, so the
# daemon then runs with --max-connections-per-address 0 (as behind a proxy:
# the limit would count the three keys and the attacker as one client).
#
# Environment: RAILVIBD, RAILVIB, JSONCHECK, SOAK_SECONDS, SOAK_RSS_MB,
# SOAK_HOSTILE.
set -u
cd "$(dirname "$0")/../.."
: "${RAILVIBD:=bin/railvibd}"
: "${RAILVIB:=bin/railvib}"
: "${JSONCHECK:=build/tools/jsoncheck}"
DURATION=${SOAK_SECONDS:-600}
RSS_MAX=${SOAK_RSS_MB:-1024}
export RAILVIB_CACHE=off

tmp=$(mktemp -d)
pid=""
loops=()
cleanup() {
    for p in "${loops[@]}"; do kill "$p" 2>/dev/null; done
    [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
passed=0
failed=0
why=""
jc() { "$JSONCHECK" "$@" 2>/dev/null; }
note() { why="${why:+$why; }$1"; }
finish() {
    if [ -z "$why" ]; then
        echo "ok   soak/$1"
        passed=$((passed + 1))
    else
        echo "FAIL soak/$1: $why"
        failed=$((failed + 1))
    fi
    why=""
}

greens() { # TAG — a tiny real job, distinct by its notes
    printf '{"kind": "greens", "notes": "%s", "frequencies": [10, 20, 40], "wavenumbers": [0.5, 1, 2], "ground": {"layers": [{"thickness": 2, "youngs_modulus": 3e7, "poisson_ratio": 0.47, "density": 1550, "loss_factor": 0.1}], "base": {"type": "halfspace", "youngs_modulus": 3.6e8, "poisson_ratio": 0.49, "density": 2000, "loss_factor": 0.1}}}' "$1"
}

# ---- the daemon and three keys ----------------------------------------------------------------
mkdir -p "$tmp/data"
keys=()
for name in alice bob carol; do
    keys+=("$("$RAILVIBD" keys create "$name" --data "$tmp/data" | tail -n 1 | tr -d '[:space:]')")
done
HOSTILE=${SOAK_HOSTILE:-0}
extra=()
if [ "$HOSTILE" = 1 ]; then
    key_m=$("$RAILVIBD" keys create mallory --data "$tmp/data" | tail -n 1 | tr -d '[:space:]')
    extra=(--max-connections-per-address 0)
fi
"$RAILVIBD" --listen 127.0.0.1:0 --data "$tmp/data" --root . --web web "${extra[@]}" >"$tmp/daemon.log" 2>&1 &
pid=$!
port=""
for _ in $(seq 200); do
    port=$(sed -n 's/.*listening on .*127\.0\.0\.1:\([0-9]*\).*/\1/p' "$tmp/daemon.log" | head -n 1)
    [ -n "$port" ] && break
    sleep 0.05
done
[ -n "$port" ] || { cat "$tmp/daemon.log"; echo "0 passed, 1 failed"; exit 1; }
BASE=http://127.0.0.1:$port

# the reference answer for every greens document here (the notes do not enter the numbers)
greens reference >"$tmp/ref_job.json"
"$RAILVIB" run "$tmp/ref_job.json" >"$tmp/ref.json" || note "the CLI failed on the reference job"
jc get "$tmp/ref.json" /Q33 >"$tmp/ref_q33"

# ---- the load -----------------------------------------------------------------------------------
# one loop per key; each request is logged as "class code seconds"; job ids to ids.KEY
load() {
    local k=$1 key=$2 end=$3 n=0 id="" r
    local log=$tmp/req.$k ids=$tmp/ids.$k
    : >"$log"
    : >"$ids"
    call() { # CLASS METHOD PATH [curl args]
        local class=$1 m=$2 p=$3 out
        shift 3
        out=$(curl -s --max-time 30 -o "$tmp/b.$k" -w '%{http_code} %{time_total}' -X "$m" \
            -H "Authorization: Bearer $key" "$@" "$BASE$p")
        echo "$class $out" >>"$log"
        code=${out%% *}
    }
    while [ "$(date +%s)" -lt "$end" ]; do
        n=$((n + 1))
        r=$((RANDOM % 10))
        if [ "$r" -lt 5 ]; then
            greens "$k $n $RANDOM" >"$tmp/j.$k"
            call submit POST /v1/jobs --data-binary "@$tmp/j.$k" -H 'Content-Type: application/json'
            id=$(jc get "$tmp/b.$k" /id)
            [ -n "$id" ] && echo "$id" >>"$ids"
        elif [ "$r" -lt 6 ]; then
            greens "$k repeated" >"$tmp/j.$k"
            call submit_repeat POST /v1/jobs --data-binary "@$tmp/j.$k" -H 'Content-Type: application/json'
            [ -n "$(jc get "$tmp/b.$k" /id)" ] && jc get "$tmp/b.$k" /id >>"$ids"
        elif [ "$r" -lt 7 ]; then
            sed "s/\"notes\": \"/\"notes\": \"$k $n cancel /" examples/ground_point_response_fig_3_17.json >"$tmp/j.$k" 2>/dev/null ||
                cp examples/ground_point_response_fig_3_17.json "$tmp/j.$k"
            call submit_long POST /v1/jobs --data-binary "@$tmp/j.$k" -H 'Content-Type: application/json'
            local lid
            lid=$(jc get "$tmp/b.$k" /id)
            if [ -n "$lid" ]; then
                echo "$lid" >>"$ids"
                call cancel DELETE "/v1/jobs/$lid"
            fi
        elif [ "$r" -lt 8 ]; then
            call list GET "/v1/jobs?limit=20"
        else
            [ -n "$id" ] && call poll GET "/v1/jobs/$id"
        fi
        sleep 0.1
    done
}
end=$(($(date +%s) + DURATION))
t_start=$(date +%s)
for i in 0 1 2; do
    load "k$i" "${keys[$i]}" "$end" &
    loops+=($!)
done
if [ "$HOSTILE" = 1 ]; then
    JSONCHECK=$JSONCHECK tests/soak/hostile.sh "$BASE" "$pid" "$key_m" "$end" "$tmp/hostile.log" &
    loops+=($!)
fi
peak_rss=0
while [ "$(date +%s)" -lt "$end" ]; do
    rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
    [ "${rss:-0}" -gt "$peak_rss" ] && peak_rss=$rss
    sleep 2
done
wait "${loops[@]}"
loops=()
t_load=$(($(date +%s) - t_start))
hwm=$(awk '/^VmHWM/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
[ "${hwm:-0}" -gt "$peak_rss" ] && peak_rss=$hwm
kill -0 "$pid" 2>/dev/null || note "railvibd died under load"
finish load/daemon_alive

if [ "$HOSTILE" = 1 ]; then
    # what the attacks met, summed over the rounds
    echo "    hostile: $(grep '^rounds' "$tmp/hostile.log")"
    for a in noauth openroute receive bigpost values headers; do
        echo "    $a: $(grep "^$a " "$tmp/hostile.log" | cut -d' ' -f2- | tr ' ' '\n' | grep . |
            awk -F: '{ n[$1] += $2 } END { for (k in n) printf "%s %d, ", k, n[k] }')"
    done
    echo "    reads: $(grep -c '^reads OK' "$tmp/hostile.log") rounds of 10 identical reads, $(grep -c '^reads DIFF' "$tmp/hostile.log") differing"
    grep -q '^rounds [1-9]' "$tmp/hostile.log" || note "no hostile round completed"
    grep '^noauth ' "$tmp/hostile.log" | grep -qv 'noauth 401:40 $' && note "an unauthenticated upload was not answered 401: $(grep '^noauth ' "$tmp/hostile.log" | grep -v 'noauth 401:40 $' | head -n 1)"
    grep '^bigpost ' "$tmp/hostile.log" | grep -qv 'bigpost 413:1' && note "a 64 MB post was not answered 413"
    grep '^values ' "$tmp/hostile.log" | grep -qv 'values 422:2 $' && note "a 16 MiB value bomb was not answered 422"
    grep -q '^reads DIFF' "$tmp/hostile.log" && note "concurrent reads of one result differed"
    finish hostile/attacks_refused
fi

# ---- every request answered, none with a 5xx ------------------------------------------------------
cat "$tmp"/req.k* >"$tmp/req.all"
n_req=$(wc -l <"$tmp/req.all")
n_5xx=$(awk '$2 ~ /^5/' "$tmp/req.all" | wc -l)
n_000=$(awk '$2 == "000"' "$tmp/req.all" | wc -l)
n_429=$(awk '$2 == "429"' "$tmp/req.all" | wc -l)
[ "$n_5xx" -eq 0 ] || note "$n_5xx requests answered 5xx"
[ "$n_000" -eq 0 ] || note "$n_000 requests got no answer"
awk '$1 ~ /^submit/ && $2 !~ /^(200|201|202)$/' "$tmp/req.all" | head -n 3 | while read -r l; do echo "    unexpected submit answer: $l"; done
[ "$(awk '$1 ~ /^submit/ && $2 !~ /^(200|201|202|429)$/' "$tmp/req.all" | wc -l)" -eq 0 ] || note "submissions with unexpected codes"
echo "    $n_req requests in ${t_load}s ($(awk -v n="$n_req" -v t="$t_load" 'BEGIN{printf "%.1f", n/t}') per second), $n_429 answered 429"
for class in submit submit_repeat submit_long cancel poll list; do
    awk -v c="$class" '$1 == c {print $3}' "$tmp/req.all" | sort -g >"$tmp/lat"
    n=$(wc -l <"$tmp/lat")
    [ "$n" -gt 0 ] || continue
    p() { sed -n "$(awk -v n="$n" -v q="$1" 'BEGIN{i=int(n*q+0.999); if(i<1)i=1; print i}')p" "$tmp/lat"; }
    echo "    latency $class (n $n): p50 $(p 0.5)s p95 $(p 0.95)s p99 $(p 0.99)s max $(tail -n 1 "$tmp/lat")s"
done
finish load/no_5xx_no_silence

# ---- every job terminal, every result right -----------------------------------------------------------
n_jobs=$(sort -u "$tmp"/ids.k* | wc -l)
deadline=$(($(date +%s) + 120))
declare -A state_count
# get URL OUT — a GET with the current key that waits out 429 answers: the
# checker is a client like any other and must keep to the per-key rate limit
# (50/s; checking 10 000 jobs back to back exceeds it)
get() {
    local code tries=0
    while :; do
        code=$(curl -s --max-time 30 -o "$2" -w '%{http_code}' -H "$auth" "$1")
        [ "$code" = 429 ] && [ $((tries += 1)) -le 60 ] || return 0
        sleep 1
    done
}
for i in 0 1 2; do
    auth="Authorization: Bearer ${keys[$i]}"
    while read -r id; do
        st=""
        while :; do
            get "$BASE/v1/jobs/$id" "$tmp/s"
            st=$(jc get "$tmp/s" /status)
            case "$st" in successful | failed | dismissed) break ;; esac
            [ "$(date +%s)" -ge "$deadline" ] && break
            sleep 0.2
        done
        state_count[$st]=$((${state_count[$st]:-0} + 1))
        # nothing here may fail: every document is a small valid job
        [ "$st" = failed ] && note "job $id failed: $(jc get "$tmp/s" /error/title): $(jc get "$tmp/s" /error/detail | head -c 200)"
        if [ "$st" = successful ] && [ "$(jc get "$tmp/s" /kind)" = greens ]; then
            get "$BASE/v1/jobs/$id/results" "$tmp/r"
            cmp -s <(jc get "$tmp/r" /Q33) "$tmp/ref_q33" || note "job $id: results differ from the CLI's"
        fi
        case "$st" in successful | failed | dismissed) ;; *) note "job $id ended the soak '$st'" ;; esac
    done < <(sort -u "$tmp/ids.k$i")
done
summary=""
for s in "${!state_count[@]}"; do summary="$summary $s ${state_count[$s]},"; done
echo "    $n_jobs jobs:${summary%,}"
finish jobs/all_terminal_results_correct

echo "    peak RSS of railvibd: $((peak_rss / 1024)) MB (limit $RSS_MAX MB)"
[ "$((peak_rss / 1024))" -le "$RSS_MAX" ] || note "peak RSS $((peak_rss / 1024)) MB"
finish memory/peak_rss_bounded

kill -TERM "$pid"
wait "$pid" 2>/dev/null
st=$?
pid=""
[ "$st" -eq 0 ] || note "railvibd exited $st on SIGTERM"
grep -qE 'Sanitizer|runtime error:' "$tmp/daemon.log" && note "sanitizer report"
finish shutdown/clean

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
