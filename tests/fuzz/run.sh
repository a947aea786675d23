#!/usr/bin/env bash
# run.sh — builds the libFuzzer harness (tests/fuzz/fuzz_job.c) with clang,
# ASan and UBSan into build-fuzz/, seeds a corpus from examples/ and the bad
# inputs of tests/cli/bad, and fuzzes for FUZZ_SECONDS (default 60) on
# FUZZ_JOBS processes (default 1).
#
#   tests/fuzz/run.sh [SECONDS]        (make fuzz FUZZ_SECONDS=600)
#
# The working corpus stays in build-fuzz/corpus between runs (not in git);
# crashes and contract violations land in build-fuzz/findings/ and make the
# script exit non-zero, printing the reproducer's name. Reproduce one with
#   build-fuzz/fuzz_job build-fuzz/findings/crash-...
# The dictionary is made from the member names of schemas/*.json, so the
# fuzzer speaks the documents' vocabulary.
set -eu
cd "$(dirname "$0")/../.."

SECONDS_TO_RUN=${1:-${FUZZ_SECONDS:-60}}
JOBS=${FUZZ_JOBS:-1}
OUT=build-fuzz
CC=${FUZZ_CC:-clang}
mkdir -p "$OUT/obj" "$OUT/corpus" "$OUT/findings"

# ---- build (every core and server object except the CLI's main) -----------------
# glibc defines CMPLX only for GCC; clang has the same builtin under its name.
FLAGS="-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y)) -O1 -g -std=c11 -D_POSIX_C_SOURCE=200809L -I. -Icore -Itests -I/usr/include/postgresql -fno-omit-frame-pointer \
       -fsanitize=address,undefined -fno-sanitize-recover=all"
objs=()
for src in core/*.c core/*/*.c server/*.c tests/fuzz/fuzz_job.c; do
    [ "$src" = server/cli.c ] && continue
    obj="$OUT/obj/$(echo "${src%.c}" | tr / _).o"
    if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ "$0" -nt "$obj" ] || [ -n "$(find core server -name '*.h' -newer "$obj" | head -1)" ]; then
        # shellcheck disable=SC2086
        $CC $FLAGS -fsanitize=fuzzer-no-link -c "$src" -o "$obj"
    fi
    objs+=("$obj")
done
# shellcheck disable=SC2086
$CC $FLAGS -fsanitize=fuzzer -o "$OUT/fuzz_job" "${objs[@]}" \
    -lcjson -lfftw3 -llapacke -lopenblas -lsqlite3 -lpq -lm -lpthread

# ---- seeds and dictionary ---------------------------------------------------------
seeds="$OUT/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"
for f in examples/*.json examples/*/*.json tests/cli/bad/*.json; do
    [ -f "$f" ] && cp "$f" "$seeds/$(echo "$f" | tr / _)"
done
{
    grep -ohE '"[a-z_0-9]+"' schemas/*.json | sort -u
    printf '%s\n' '"{"' '"}"' '"["' '"]"' '":"' '","' '"null"' '"true"' '"false"' '"-0"' '"1e308"' \
        '"1e-320"' '"\\u0000"' '"\\ud800"' '"NaN"' '"Infinity"' '"halfspace"' '"rigid"' '"winkler"' \
        '"ballasted"' '"slab"' '"generic"' '"beam"' '"spring"' '"bar"'
} >"$OUT/job.dict"

# ---- fuzz ---------------------------------------------------------------------------
echo "fuzz: $SECONDS_TO_RUN s on $JOBS process(es); corpus $OUT/corpus ($(ls "$OUT/corpus" | wc -l) inputs), seeds $(ls "$seeds" | wc -l)"
log="$OUT/fuzz.log"
set +e
# -close_fd_mask=3: the one-line problem summaries validation writes to
# stderr would drown the fuzzer's lines; libFuzzer keeps its own (and the
# sanitizers') reports on a duplicate of stderr.
# -jobs/-workers only when asked: libFuzzer then writes fuzz-N.log into the
# current directory, so it runs inside $OUT
parallel=""
[ "$JOBS" -gt 1 ] && parallel="-jobs=$JOBS -workers=$JOBS"
# shellcheck disable=SC2086
(cd "$OUT" && ./fuzz_job -max_total_time="$SECONDS_TO_RUN" -dict=job.dict -max_len=65536 \
    -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 -close_fd_mask=3 \
    -artifact_prefix=findings/ $parallel corpus seeds) >"$log" 2>&1
rc=$?
set -e
[ "$JOBS" -gt 1 ] && cat "$OUT"/fuzz-*.log >>"$log"
grep -E '^#[0-9]+.*(DONE|pulse|NEW)' "$log" | tail -n 3 || true
grep -E '^stat::' "$log" || true
grep -E 'ERROR|contract violated|SUMMARY' "$log" | head -n 20 || true
findings=$(ls "$OUT/findings" | wc -l)
echo "fuzz: exit $rc, $findings finding(s) in $OUT/findings; log $log"
[ "$rc" -eq 0 ] && [ "$findings" -eq 0 ]
