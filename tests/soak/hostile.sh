#!/usr/bin/env bash
# hostile.sh — the attacks of issue 16 in rounds against one running railvibd,
# beside the soak's ordinary load (tests/soak/soak.sh with SOAK_HOSTILE=1):
#
#   hostile.sh BASE PID KEY END LOG
#
# Until the epoch second END, each round (about 15 s) makes, against BASE
# (loopback only), with KEY a key of its own where one is needed:
#   noauth    40 connections declaring 16 MiB without a key, 1 MiB sent, stalled
#   openroute 20 stalled 16 MiB posts to /healthz (a route open to anyone)
#   receive   20 connections with the key declaring 16 MiB, 8 MiB sent, stalled
#   bigpost   a 64 MB POST from urllib (no Expect: 100-continue)
#   values    two concurrent 16 MiB bodies of [0,0,...]
#   headers   20 connections sending a header line a second (the header deadline)
#   reads     10 concurrent reads of its own 10 MB result
# and appends one line per attack to LOG: "ATTACK statuses..." (the answers
# its clients saw), or "reads OK|DIFF n". Standard tools and python3 only;
# every client is bounded in time.
set -u
cd "$(dirname "$0")/../.."
BASE=$1
PID=$2
KEY=$3
END=$4
LOG=$5
PORT=${BASE##*:}
: "${JSONCHECK:=build/tools/jsoncheck}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
statuses() { echo "$1" | tr ' ' '\n' | sed -n 's/^statuses=//p' | tr ',' '\n' | sort | uniq -c | awk '{printf "%s:%s ", $2, $1}'; }

# its own large result: 200 x 200 greens (~10 MB)
GROUND=$("$JSONCHECK" get examples/greens_softer_table_1_7.json /ground)
python3 -c 'import json, sys
n = 200
print(json.dumps({"kind": "greens", "notes": "hostile", "ground": json.loads(sys.argv[1]),
                  "frequencies": [1 + 99 * i / (n - 1) for i in range(n)],
                  "wavenumbers": [0.01 + 2 * i / (n - 1) for i in range(n)]}))' "$GROUND" >"$tmp/big.json"
big=$(curl -s --max-time 30 -H "Authorization: Bearer $KEY" --data-binary "@$tmp/big.json" "$BASE/v1/jobs" |
    "$JSONCHECK" get /dev/stdin /id 2>/dev/null)
python3 -c 'import sys; n = (16 * 1024 * 1024 - 2) // 2; sys.stdout.write("[" + "0," * (n - 1) + "0]")' >"$tmp/zeros.json"

slow_headers() { # N SECONDS: connections sending a header line a second; prints how many the daemon cut
    timeout $(($2 + 10)) python3 - "$PORT" "$1" "$2" <<'PY'
import socket, sys, time
port, n, secs = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
socks = []
for _ in range(n):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
    s.settimeout(0.05)
    socks.append(s)
cut = set()
t0 = time.monotonic()
while time.monotonic() - t0 < secs and len(cut) < n:
    for i, s in enumerate(socks):
        if i in cut:
            continue
        try:
            s.sendall(b"X-Slow: 1\r\n")
            if s.recv(4096) == b"":
                cut.add(i)
        except socket.timeout:
            pass
        except OSError:
            cut.add(i)
    time.sleep(1)
print(f"cut:{len(cut)} open:{n - len(cut)}")
PY
}

round=0
while [ "$(date +%s)" -lt "$END" ]; do
    round=$((round + 1))
    slow_headers 20 12 >"$tmp/headers" &
    sh=$!
    out=$(python3 tests/service/stalled_uploads.py "$PORT" "$PID" 40 16777216 1048576 2)
    echo "noauth $(statuses "$out")" >>"$LOG"
    out=$(STALL_PATH=/healthz python3 tests/service/stalled_uploads.py "$PORT" "$PID" 20 16777216 4194304 2)
    echo "openroute $(statuses "$out")" >>"$LOG"
    out=$(python3 tests/service/stalled_uploads.py "$PORT" "$PID" 20 16777216 8388608 3 "Authorization: Bearer $KEY")
    echo "receive $(statuses "$out")" >>"$LOG"
    st=$(timeout 30 python3 - "$BASE/v1/jobs" "$KEY" <<'PY'
import sys, urllib.request, urllib.error
try:
    urllib.request.urlopen(urllib.request.Request(sys.argv[1], data=b" " * (64 << 20),
        headers={"Authorization": "Bearer " + sys.argv[2], "Content-Type": "application/json"}), timeout=20)
    print("200")
except urllib.error.HTTPError as e:
    print(e.code)
except Exception as e:
    print(type(e).__name__)
PY
)
    echo "bigpost $st:1" >>"$LOG"
    vp=()
    for i in 1 2; do
        curl -s --max-time 30 -o /dev/null -w '%{http_code}\n' -H "Authorization: Bearer $KEY" \
            --data-binary "@$tmp/zeros.json" "$BASE/v1/jobs" >"$tmp/values.$i" &
        vp+=($!)
    done
    wait "${vp[@]}"
    echo "values $(cat "$tmp"/values.* | sort | uniq -c | awk '{printf "%s:%s ", $2, $1}')" >>"$LOG"
    if [ -n "$big" ]; then
        rp=()
        for i in $(seq 10); do
            (curl -s --max-time 60 -H "Authorization: Bearer $KEY" "$BASE/v1/jobs/$big/results" | md5sum >"$tmp/read.$i") &
            rp+=($!)
        done
        wait "${rp[@]}"
        n=$(cat "$tmp"/read.* | sort -u | wc -l)
        [ "$n" = 1 ] && echo "reads OK $(cut -c1-8 "$tmp/read.1")" >>"$LOG" || echo "reads DIFF $n" >>"$LOG"
    fi
    wait "$sh"
    echo "headers $(cat "$tmp/headers")" >>"$LOG"
done
echo "rounds $round" >>"$LOG"
