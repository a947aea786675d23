#!/usr/bin/env bash
# bad_http.sh — hostile HTTP against a real railvibd (issue 7, docs/robustness.md):
# wrong methods, path traversal variants in the static files, slow-loris
# connections (headers and bodies that never finish), oversize and lying
# Content-Length, garbage request lines, huge headers, bad query parameters,
# non-UTF-8 and deeply nested bodies, a burst of connections, two
# Content-Length headers (smuggling), the per-address connection limit and
# the header deadline (a second daemon). Each case expects
# a clear 4xx (problem+json where the API answers) — or, for a stalled client,
# nothing at all — and after every case the daemon must still answer
# GET /healthz with 200 from a fresh connection.
#
# Everything goes to 127.0.0.1 only; every loop is bounded in count and time.
# Complements tests/service/run.sh (which has the ordinary error paths).
# Each case prints "ok   http/NAME" or "FAIL http/NAME: reason"; the last line
# is "N passed, N failed".
#
# Environment: RAILVIBD, JSONCHECK (binaries).
set -u
cd "$(dirname "$0")/../.."

: "${RAILVIBD:=bin/railvibd}"
: "${JSONCHECK:=build/tools/jsoncheck}"
export RAILVIB_CACHE=off

tmp=$(mktemp -d)
pid=""
pid2=""
stalled=()
cleanup() {
    for p in "${stalled[@]}"; do kill "$p" 2>/dev/null; done
    [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null
    [ -n "$pid2" ] && kill -9 "$pid2" 2>/dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
passed=0
failed=0
why=""

jc() { "$JSONCHECK" "$@" 2>/dev/null; }
note() { why="${why:+$why; }$1"; }
finish() {
    healthy || note "daemon unhealthy afterwards (healthz $code)"
    if [ -z "$why" ]; then
        echo "ok   http/$1"
        passed=$((passed + 1))
    else
        echo "FAIL http/$1: $why"
        failed=$((failed + 1))
    fi
    why=""
}

# req METHOD PATH [curl args] — code, body in $tmp/body, headers in $tmp/hdr
req() {
    local m=$1 p=$2
    shift 2
    code=$(curl -s --max-time 20 --path-as-is -o "$tmp/body" -D "$tmp/hdr" -w '%{http_code}' \
        -X "$m" "$@" "$BASE$p")
}
healthy() {
    req GET /healthz
    [ "$code" = 200 ] && [ "$(jc get "$tmp/body" /status)" = ok ]
}
is_4xx() { case "$code" in 4??) return 0 ;; esac; note "HTTP $code, expected 4xx"; return 1; }
is_problem() {
    grep -qi '^content-type: application/problem+json' "$tmp/hdr" || note "not problem+json"
    jc valid "$tmp/body" || note "body is not JSON: $(head -c 120 "$tmp/body")"
}
# raw BYTES-FILE — sends the file as-is on a fresh TCP connection, reads the
# answer for at most 10 s into $tmp/raw; sets code from its status line
raw() {
    timeout 10 bash -c "exec 3<>/dev/tcp/127.0.0.1/$PORT; cat '$1' >&3; cat <&3" >"$tmp/raw" 2>/dev/null
    code=$(head -n 1 "$tmp/raw" | awk '{print $2}')
    echo "    raw answer: $(head -n 1 "$tmp/raw" | tr -d "\r")"
}

# ---- the daemon ------------------------------------------------------------------------

# port_of LOG — the port of the start-up line in LOG (waits up to 10 s)
port_of() {
    local p=""
    for _ in $(seq 200); do
        p=$(sed -n 's/.*listening on .*127\.0\.0\.1:\([0-9]*\).*/\1/p' "$1" | head -n 1)
        [ -n "$p" ] && break
        sleep 0.05
    done
    echo "$p"
}

# the slow-loris and burst cases stand for many clients, but every test
# connection comes from 127.0.0.1: no per-address limit here (see conn/*)
mkdir -p "$tmp/data"
"$RAILVIBD" --open --listen 127.0.0.1:0 --data "$tmp/data" --root . --web web --max-body 1048576 \
    --max-connections-per-address 0 >"$tmp/daemon.log" 2>&1 &
pid=$!
PORT=$(port_of "$tmp/daemon.log")
if [ -z "$PORT" ]; then
    echo "railvibd did not start:"
    cat "$tmp/daemon.log"
    echo "0 passed, 1 failed"
    exit 1
fi
BASE=http://127.0.0.1:$PORT

# ---- wrong methods ---------------------------------------------------------------------

for mp in "PUT /v1/jobs" "PATCH /v1/jobs" "DELETE /v1/presets" "POST /healthz" "PUT /v1/run" \
    "DELETE /v1/jobs" "POST /openapi.yaml" "BREW /v1/jobs"; do
    req ${mp% *} "${mp#* }"
    is_4xx && is_problem
    finish "method/${mp% *}_${mp#* }"
done

# ---- path traversal in the static files ---------------------------------------------------

for p in '/static/..%2f..%2fMakefile' '/static/%252e%252e/%252e%252e/Makefile' '/static//etc/passwd' \
    '/static/....//....//Makefile' '/static/..\..\Makefile' '/static/%2e%2e%5c%2e%2e%5cMakefile' \
    '/static/.%00./Makefile' '/static/%c0%ae%c0%ae/Makefile' '/..;/Makefile' '/static/web/../../.git/HEAD'; do
    req GET "$p"
    if grep -qE '^(# railvib — build|root:|ref: refs/)' "$tmp/body"; then note "served a file outside web/"; fi
    is_4xx
    finish "traversal/$(echo "$p" | tr -c 'A-Za-z0-9._-' '_')"
done
req GET "/static/$(head -c 20000 /dev/zero | tr '\0' a)"
is_4xx
finish traversal/very_long_path

# ---- slow-loris: connections that never finish -------------------------------------------

# 40 connections that send half a request line and stall, 40 that promise a
# 1000-byte body and send 10 bytes: the daemon keeps serving others meanwhile
for i in $(seq 40); do
    (exec 3<>/dev/tcp/127.0.0.1/"$PORT" && printf 'GET /healthz HTT' >&3 && sleep 30) 2>/dev/null &
    stalled+=($!)
    (exec 3<>/dev/tcp/127.0.0.1/"$PORT" &&
        printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{"kind": "gr' >&3 &&
        sleep 30) 2>/dev/null &
    stalled+=($!)
done
sleep 1
t0=$(date +%s%N)
healthy || note "healthz failed with 80 stalled connections"
dt=$((($(date +%s%N) - t0) / 1000000))
[ "$dt" -lt 5000 ] || note "healthz took ${dt} ms with 80 stalled connections"
req GET /v1/presets
[ "$code" = 200 ] || note "presets answered $code with 80 stalled connections"
finish slowloris/others_still_served
for p in "${stalled[@]}"; do kill "$p" 2>/dev/null; done
wait "${stalled[@]}" 2>/dev/null
stalled=()
finish slowloris/stalled_clients_gone

# ---- sizes and lying lengths ---------------------------------------------------------------

printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: 1000000000000\r\n\r\n{}' >"$tmp/req"
raw "$tmp/req"
case "$code" in 413 | 400) ;; *) note "a 1e12-byte Content-Length answered '$code', expected 413" ;; esac
finish size/content_length_1e12

head -c 2000000 /dev/zero | tr '\0' ' ' >"$tmp/big"
req POST /v1/jobs --data-binary "@$tmp/big" -H 'Content-Type: application/json'
[ "$code" = 413 ] || note "2 MB body answered $code, expected 413"
finish size/body_over_max_body

req POST /v1/jobs --data-binary "@$tmp/big" -H 'Content-Type: application/json' -H 'Transfer-Encoding: chunked'
[ "$code" = 413 ] || note "2 MB chunked body answered $code, expected 413"
finish size/chunked_body_over_max_body

printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: 5\r\n\r\n{"kind": "greens"}' >"$tmp/req"
raw "$tmp/req"
case "$code" in 4??) ;; *) note "a body longer than its Content-Length answered '$code'" ;; esac
finish size/body_longer_than_content_length

# a Content-Length over --max-body from a client that does not wait for
# "100 Continue": 413 on the headers, before the body, and the connection closed
timeout 10 python3 - "$PORT" >"$tmp/raw" 2>/dev/null <<'PY'
import socket, sys, time
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=5)
s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
          b"Content-Length: 2000000\r\n\r\n")
t0 = time.monotonic()
try:
    for _ in range(24):  # 1.5 MB of the 2 MB, then stall
        s.sendall(b" " * 65536)
except OSError:
    pass
got = b""
try:
    while len(got) < 65536:
        b = s.recv(65536)
        if not b:
            break
        got += b
except OSError:
    pass
sys.stdout.write(f"{time.monotonic() - t0:.3f}\n" + got.decode("latin-1"))
PY
code=$(sed -n 2p "$tmp/raw" | awk '{print $2}')
[ "$code" = 413 ] || note "a 2 MB Content-Length without Expect answered '$code', expected 413"
grep -qi '^content-type: application/problem+json' "$tmp/raw" || note "the 413 is not problem+json"
grep -qi '^connection: close' "$tmp/raw" || note "the 413 does not close the connection"
awk 'NR == 1 { exit !($1 < 5) }' "$tmp/raw" || note "the 413 took $(head -n 1 "$tmp/raw") s"
finish size/content_length_over_max_body_without_expect

{ printf 'GET /healthz HTTP/1.1\r\nHost: x\r\nX-Junk: '; head -c 200000 /dev/zero | tr '\0' a; printf '\r\n\r\n'; } >"$tmp/req"
raw "$tmp/req"
case "$code" in 4?? | "") ;; *) note "a 200 kB header answered '$code'" ;; esac
finish size/huge_header

# ---- garbage on the wire ---------------------------------------------------------------------

printf 'HELLO\r\n\r\n' >"$tmp/req"
raw "$tmp/req"
case "$code" in 4?? | "") ;; *) note "a garbage request line answered '$code'" ;; esac
finish wire/garbage_request_line

head -c 4096 /dev/urandom >"$tmp/req"
raw "$tmp/req"
case "$code" in 4?? | "") ;; *) note "random bytes answered '$code'" ;; esac
finish wire/random_bytes

printf 'GET /healthz HTTP/9.9\r\nHost: x\r\nConnection: close\r\n\r\n' >"$tmp/req"
raw "$tmp/req"
case "$code" in 4?? | 5?? | "") ;; 200) ;; *) note "HTTP/9.9 answered '$code'" ;; esac
finish wire/unknown_http_version

# ---- ambiguous message length (request smuggling) --------------------------------------------

# two Content-Length headers: libmicrohttpd alone reads the body by the first
# and parses the rest as a second request; a proxy in front may count by the
# other. The answer must be one 400 and nothing from the remainder.
njobs() { req GET /v1/jobs; jc get "$tmp/body" /total; }
before=$(njobs)
job='{"kind": "greens"}'
inner='{"kind":"dispersion","max_frequency":5,"ground":{"layers":[{"thickness":2,"youngs_modulus":3e7,"poisson_ratio":0.3,"density":1500,"loss_factor":0.1}],"base":{"type":"rigid"}}}'
smuggled=$(printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: %s\r\n\r\n%s' "${#inner}" "$inner")
for order in short_first long_first; do
    body="$job$smuggled"
    if [ $order = short_first ]; then a=${#job} b=${#body}; else a=${#body} b=${#job}; fi
    printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: %s\r\nContent-Length: %s\r\n\r\n%s' \
        "$a" "$b" "$body" >"$tmp/req"
    raw "$tmp/req"
    [ "$code" = 400 ] || note "two Content-Length headers answered '$code', expected 400"
    n=$(grep -c '^HTTP/1' "$tmp/raw")
    [ "$n" = 1 ] || note "$n answers on one connection: the remainder was read as a request"
    grep -qi '^content-type: application/problem+json' "$tmp/raw" || note "the 400 is not problem+json"
    grep -q 'ambiguous-length' "$tmp/raw" || note "the problem does not name the rule"
    finish "framing/two_content_lengths_$order"
done
printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 4\r\nTransfer-Encoding: chunked\r\n\r\n12\r\n{"kind": "greens"}\r\n0\r\n\r\n' >"$tmp/req"
raw "$tmp/req"
[ "$code" = 400 ] || note "Content-Length with Transfer-Encoding answered '$code', expected 400"
grep -qi '^content-type: application/problem+json' "$tmp/raw" || note "the 400 is not problem+json"
finish framing/content_length_and_chunked
after=$(njobs)
[ "$after" = "$before" ] || note "jobs before $before, after $after: a smuggled request was run"
finish framing/nothing_smuggled

# ---- bodies ---------------------------------------------------------------------------------

printf '{"kind": "gr\xffeens"}' >"$tmp/job"
req POST /v1/jobs --data-binary "@$tmp/job" -H 'Content-Type: application/json'
[ "$code" = 422 ] || note "non-UTF-8 body answered $code, expected 422"
is_problem
python3 -c 'import sys; open(sys.argv[1],"rb").read().decode("utf-8")' "$tmp/body" 2>/dev/null ||
    note "the problem is not UTF-8"
finish body/non_utf8

{ head -c 100000 /dev/zero | tr '\0' '['; } >"$tmp/job"
req POST /v1/jobs --data-binary "@$tmp/job" -H 'Content-Type: application/json'
case "$code" in 400 | 422) ;; *) note "100 000 '[' answered $code" ;; esac
finish body/deep_nesting

printf '{"kind": "greens", "frequencies": [%s1]}' "$(printf '1,%.0s' $(seq 100000))" >"$tmp/job"
req POST /v1/jobs --data-binary "@$tmp/job" -H 'Content-Type: application/json'
[ "$code" = 422 ] || note "a 100 001-point array answered $code, expected 422"
finish body/huge_array

req POST /v1/jobs --data-binary '' -H 'Content-Type: application/json'
[ "$code" = 400 ] || note "an empty body answered $code, expected 400"
finish body/empty

# ---- query parameters -------------------------------------------------------------------------

for q in 'limit=-1' 'limit=1e99' 'offset=abc' 'status=bogus' 'limit=%00' 'limit=18446744073709551617'; do
    req GET "/v1/jobs?$q"
    [ "$code" = 400 ] || note "?$q answered $code, expected 400"
    finish "query/$(echo "$q" | tr -c 'A-Za-z0-9._-' '_')"
done

# ---- a burst of connections --------------------------------------------------------------------

burst=()
for _ in $(seq 200); do
    curl -s --max-time 20 -o /dev/null "$BASE/healthz" &
    burst+=($!)
done
wait "${burst[@]}"
finish burst/200_connections

# ---- connection limits: a second daemon, 4 connections per address, 2 s for headers ------------

mkdir -p "$tmp/data2"
"$RAILVIBD" --open --listen 127.0.0.1:0 --data "$tmp/data2" --root . --web web \
    --max-connections-per-address 4 --header-timeout 2 >"$tmp/daemon2.log" 2>&1 &
pid2=$!
PORT2=$(port_of "$tmp/daemon2.log")
[ -n "$PORT2" ] || note "the second railvibd did not start: $(head -c 300 "$tmp/daemon2.log")"
# four connections held open in the middle of a body (past their headers, so
# the header deadline does not close them); the fifth is closed unanswered
held=()
for i in 1 2 3 4; do
    (exec 3<>/dev/tcp/127.0.0.1/"$PORT2" &&
        printf 'POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{"kind"' >&3 &&
        sleep 20) 2>/dev/null &
    held+=($!)
done
sleep 1
c5=$(curl -s --max-time 5 -o /dev/null -w '%{http_code}' "http://127.0.0.1:$PORT2/healthz")
[ "$c5" = 000 ] || note "a fifth connection from the same address was answered $c5"
for p in "${held[@]}"; do kill "$p" 2>/dev/null; done
wait "${held[@]}" 2>/dev/null
sleep 0.5
c6=$(curl -s --max-time 5 -o /dev/null -w '%{http_code}' "http://127.0.0.1:$PORT2/healthz")
[ "$c6" = 200 ] || note "after the four closed, a new connection was answered '$c6'"
BASE2=$BASE BASE=http://127.0.0.1:$PORT2
finish conn/per_address_limit

# headers sent one line every 0.5 s for up to 10 s (each byte restarts
# libmicrohttpd's own timeout): the header deadline closes the connection
timeout 15 python3 - "$PORT2" >"$tmp/raw" 2>/dev/null <<'PY'
import socket, sys, time
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=5)
s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
t0 = time.monotonic()
s.settimeout(0.5)
end = "still-open"
while time.monotonic() - t0 < 10:
    try:
        s.sendall(b"X-Slow: 1\r\n")
        if s.recv(4096) == b"":
            end = "closed"
            break
    except socket.timeout:
        continue
    except OSError:
        end = "closed"
        break
print(f"{end} {time.monotonic() - t0:.2f}")
PY
read -r end secs <"$tmp/raw"
[ "$end" = closed ] || note "a connection still sending headers after 10 s was ${end:-?}"
awk -v s="${secs:-99}" 'BEGIN { exit !(s >= 1.5 && s < 5) }' || note "closed after ${secs:-?} s with --header-timeout 2"
finish conn/header_deadline
BASE=$BASE2
kill -TERM "$pid2" 2>/dev/null
wait "$pid2" 2>/dev/null
pid2=""

kill -TERM "$pid"
wait "$pid" 2>/dev/null
st=$?
[ "$st" -eq 0 ] || note "railvibd exited with status $st after SIGTERM"
pid=""
if grep -qE 'Sanitizer|runtime error:' "$tmp/daemon.log"; then note "sanitizer report in the log"; fi
code=200
healthy() { return 0; }
finish shutdown/clean

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
