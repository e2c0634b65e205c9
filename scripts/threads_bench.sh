#!/usr/bin/env bash
# Threads (issue 22 goal 6): the frictional paper block (scenes/paper/block.toml,
# mu = 0.3) at n x n nodes run with RAYON_NUM_THREADS=1 and =2, interleaved,
# REPS times per cell; prints a markdown table of medians (wall time and the
# stage times of summary.json), the speed-up of 2 threads over 1, and the load
# average before and after (rayon drives faer's factorisation and products and
# our assembly and shape functions).
# Usage: scripts/threads_bench.sh [-r REPS] [n ...]   (default REPS 3, n 81 161)
set -euo pipefail
cd "$(dirname "$0")/.."
reps=3
while getopts "r:" opt; do
  case $opt in
    r) reps=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(81 161)
cargo build --release --locked --quiet --bin lcrpim
bin=target/release/lcrpim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for n in "${sizes[@]}"; do
  scripts/frictional_block.sh "$n" "$n" "$tmp/block$n.toml"
done
for rep in $(seq "$reps"); do
  for n in "${sizes[@]}"; do
    for threads in 1 2; do
      out="$tmp/out-$n-$threads-$rep"
      start=$(date +%s.%N)
      RAYON_NUM_THREADS=$threads "$bin" run "$tmp/block$n.toml" --out "$out" --quiet > /dev/null
      end=$(date +%s.%N)
      python3 - "$n" "$threads" "$start" "$end" "$out/summary.json" >> "$tmp/rows" <<'PY'
import json, sys
n, threads, start, end, summ = sys.argv[1:]
d = json.load(open(summ))
s = d["stage_seconds"]
nodes = sum(b["nodes"] for b in d["bodies"])
print("\t".join(map(str, [n, threads, nodes, float(end) - float(start), s["bodies"],
      s["factorisation"], s["condensation"], s["steps"]])))
PY
    done
  done
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$tmp/rows" "$load0" "$load1" "$reps" <<'PY'
import statistics as st, sys
rows = [l.split("\t") for l in open(sys.argv[1])]
print(f"Load average (1, 5, 15 min) before: {sys.argv[2]}; after: {sys.argv[3]}; "
      f"{sys.argv[4]} interleaved runs per cell, medians.\n")
print("| n x n | nodes | threads | total s | bodies s | factorisation s | condensation s | steps s | total 1 thread / this |")
print("|---|---|---|---|---|---|---|---|---|")
cells = {}
for r in rows:
    cells.setdefault((int(r[0]), int(r[1])), []).append([float(x) for x in r[3:]])
for (n, threads) in sorted(cells):
    m = [st.median(c[i] for c in cells[(n, threads)]) for i in range(5)]
    one = st.median(c[0] for c in cells[(n, 1)])
    nodes = next(r[2] for r in rows if int(r[0]) == n)
    print(f"| {n} | {nodes} | {threads} | {m[0]:.2f} | {m[1]:.2f} | {m[2]:.2f} | {m[3]:.3f} | {m[4]:.2f} | {one / m[0]:.2f} |")
PY
