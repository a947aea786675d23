#!/usr/bin/env bash
# passby_plots.sh — the pass-by figures of docs/validation.md §7: runs every
# examples/passby/*.json (docs/plots/passby_examples.py writes them) with a
# table cache, extracts the band levels and draws docs/img/passby_*.png.
#   docs/plots/passby_plots.sh [CACHE_FILE]     (default build/plots/passby-cache.db)
# Cold (new sites' H tables and |G|² profiles) it takes minutes per site on
# two cores; with the cache warm, seconds per job. Needs python3 and gnuplot.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
cache=${1:-build/plots/passby-cache.db}
out=build/plots/passby
mkdir -p "$out/results" "$out/data" docs/img
make --no-print-directory bin/railvib >/dev/null
python3 docs/plots/passby_examples.py
for job in examples/passby/*.json; do
    name=$(basename "$job" .json)
    start=$(date +%s.%N)
    bin/railvib run --cache "$cache" "$job" > "$out/results/$name.json"
    awk -v n="$name" -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%-32s %7.1f s\n", n, b - a }'
done
python3 docs/plots/passby_extract.py "$out/results" "$out/data"
gnuplot -e "data='$out/data'; img='docs/img'" docs/plots/passby.gp
echo "drawn docs/img/passby_*.png"
# the three contacts side by side: receptances from make_plots.sh's jobs, levels from these
if [[ -s build/plots/data/receptance_ledsgard_rigid.dat ]]; then
    gnuplot -e "data='build/plots/data'; pdata='$out/data'; img='docs/img'" docs/plots/contacts.gp
    echo "drawn docs/img/contacts.png"
else
    echo "docs/img/contacts.png not drawn: run docs/plots/make_plots.sh first (its Ledsgard receptances)"
fi
