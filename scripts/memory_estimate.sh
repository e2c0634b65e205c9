#!/usr/bin/env bash
# The resource guard's memory estimate beside the measured peak (VmHWM),
# both read from summary.json: the frictionless block of
# scenes/block-frictionless.toml at n x n nodes, and the bundled scenes.
# Usage: scripts/memory_estimate.sh [n ...]   (default 41 81 121 161 201)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/lcrpim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(41 81 121 161 201)
echo "Load average (1, 5, 15 min) before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| scene | nodes | estimate MB | peak MB | estimate / peak |"
echo "|---|---|---|---|---|"
report() {
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[2] + "/summary.json"))
m = d["memory"]
nodes = sum(b["nodes"] for b in d["bodies"])
print(f"| {sys.argv[1]} | {nodes} | {m['estimate_bytes']/1e6:.0f} | {m['peak_bytes']/1e6:.0f} | {m['estimate_bytes']/m['peak_bytes']:.2f} |")
PY
}
for n in "${sizes[@]}"; do
  sed "s/nx = 21, ny = 21/nx = $n, ny = $n/" scenes/block-frictionless.toml > "$tmp/block$n.toml"
  "$bin" run "$tmp/block$n.toml" --out "$tmp/out$n" --quiet
  report "block $n x $n" "$tmp/out$n"
done
for s in scenes/*.toml; do
  name=$(basename "$s" .toml)
  "$bin" run "$s" --out "$tmp/$name" --quiet
  report "$name" "$tmp/$name"
done
echo
echo "Load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
