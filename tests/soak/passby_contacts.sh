#!/usr/bin/env bash
# passby_contacts.sh — the Ledsgård X2000 pass-by at 200 km/h (thesis figs
# 8.20-8.23, examples/passby/ledsgard_x2000_200kmh*.json) on the passive
# contacts, cold (issue 15): on the default strip mean and on the rigid strip
# the rms wheel-rail force of every wheelset stays below a third of its static
# load (the linear contact's validity, docs/validation.md §7) and the job warns
# of no active track; on the thesis's centre line it warns of both (the
# reason the default changed). Too slow for `make test` (cold: about 2 min on the
# strip mean, the centre line reusing its profiles, 4-6 min on the rigid strip,
# on two shared cores), so part of `make soak`. Prints "N passed, N failed".
#
# Environment: RAILVIB.
set -u
cd "$(dirname "$0")/../.."
: "${RAILVIB:=bin/railvib}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

# check RESULT EXPECT — EXPECT "passive": forces < P/3, no active-track warning;
# "active": both warnings present
check() {
    python3 - "$1" "$2" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
loads = r["train"]["axle_loads"]
rms = r["wheel_rail_forces"]["force_rms"]
worst = max(f / p for f, p in zip(rms, loads))
active = [w for w in r["warnings"] if "Im > 0" in w]
heavy = [w for w in r["warnings"] if "times the static load" in w]
print("    contact %s: largest rms force %.3f of the static load; %d active-track, %d force warnings"
      % (r["contact"], worst, len(active), len(heavy)))
if sys.argv[2] == "passive":
    ok = worst < 1 / 3 and not active and not heavy
else:
    ok = worst > 1 / 3 and bool(active) and bool(heavy)
sys.exit(0 if ok else 1)
PY
}

for c in "" _centre_line _rigid; do
    name=ledsgard_x2000_200kmh$c
    expect=passive
    [ "$c" = _centre_line ] && expect=active
    start=$(date +%s)
    if "$RAILVIB" --cache "$tmp/cache.db" run "examples/passby/$name.json" >"$tmp/out.json" 2>"$tmp/err" &&
        check "$tmp/out.json" "$expect"; then
        echo "ok   passby_contacts/$name ($(($(date +%s) - start)) s)"
        passed=$((passed + 1))
    else
        echo "FAIL passby_contacts/$name: expected $expect ($(head -c 300 "$tmp/err"))"
        failed=$((failed + 1))
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
