#!/usr/bin/env bash
# The resource guard's memory estimates beside the measured peak (VmHWM),
# all read from summary.json: the early estimate (from the scene alone,
# memory.initial_estimate_bytes), the refined one (after the symbolic
# factorisations, memory.estimate_bytes) and the peak (memory.peak_bytes).
# Scenes: the frictionless block of scenes/block-frictionless.toml at
# n x n nodes, the frictional paper block (scripts/frictional_block.sh) at
# n x n, the Hertz cylinder of scenes/hertz.toml with more rings and arc
# nodes, and every bundled scene. One run at a time (the largest hold
# about 5 GB).
# Usage: scripts/memory_estimate.sh [-b "n ..."] [-f "n ..."] [-c "RINGSxARC ..."]
#   -b  frictionless block sizes (default 41 81 121 161 201 321)
#   -f  frictional block sizes (default 41 161 321)
#   -c  Hertz cylinder grids (default 128x201 256x401 362x567)
set -euo pipefail
cd "$(dirname "$0")/.."
blocks="41 81 121 161 201 321"
friction="41 161 321"
cylinders="128x201 256x401 362x567"
while getopts "b:f:c:" opt; do
  case $opt in
    b) blocks=$OPTARG ;;
    f) friction=$OPTARG ;;
    c) cylinders=$OPTARG ;;
    *) sed -n 2,14p "$0"; exit 2 ;;
  esac
done
cargo build --release --quiet
bin=target/release/lcrpim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "Load average (1, 5, 15 min) before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| scene | nodes | early estimate MB | refined estimate MB | peak MB | early / peak | refined / peak |"
echo "|---|---|---|---|---|---|---|"
report() {
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[2] + "/summary.json"))
m = d["memory"]
nodes = sum(b["nodes"] for b in d["bodies"])
early, refined, peak = m["initial_estimate_bytes"], m["estimate_bytes"], m["peak_bytes"]
print(f"| {sys.argv[1]} | {nodes} | {early/1e6:.0f} | {refined/1e6:.0f} | {peak/1e6:.0f} "
      f"| {early/peak:.2f} | {refined/peak:.2f} |")
PY
}
one() {
  "$bin" run "$2" --out "$tmp/out" --quiet --force
  report "$1" "$tmp/out"
}
for n in $blocks; do
  sed "s/nx = 21, ny = 21/nx = $n, ny = $n/" scenes/block-frictionless.toml > "$tmp/block.toml"
  one "block $n x $n" "$tmp/block.toml"
done
for n in $friction; do
  scripts/frictional_block.sh "$n" "$n" "$tmp/friction.toml"
  one "block mu = 0.3, $n x $n" "$tmp/friction.toml"
done
for g in $cylinders; do
  rings=${g%x*}
  arc=${g#*x}
  sed "s/rings = 64, arc_nodes = 101/rings = $rings, arc_nodes = $arc/" scenes/hertz.toml > "$tmp/hertz.toml"
  grep -q "rings = $rings, arc_nodes = $arc" "$tmp/hertz.toml"
  one "hertz, $rings rings x $arc" "$tmp/hertz.toml"
done
for s in scenes/*.toml; do
  one "$(basename "$s" .toml)" "$s"
done
echo
echo "Load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
