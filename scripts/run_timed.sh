#!/usr/bin/env bash
# One `lcrpim run SCENE` under /usr/bin/time -v: prints a markdown table of
# its wall time, peak RSS, the stage seconds (solve: factorisation, pairs,
# condensation and steps), memory estimates and LCP rows of its
# summary.json and the linear solver of each body, with the load average
# before and after.
#
# Usage: scripts/run_timed.sh [-b BIN] SCENE   (default BIN target/release/lcrpim)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/lcrpim
while getopts "b:" opt; do
  case $opt in
    b) bin=$OPTARG ;;
    *) echo "usage: $0 [-b BIN] SCENE" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 1 ] || { echo "usage: $0 [-b BIN] SCENE" >&2; exit 2; }
[ -x "$bin" ] || cargo build --release --locked -q
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/time -v "$bin" run "$1" --out "$tmp/out" --quiet 2> "$tmp/time.txt" > /dev/null \
  || { cat "$tmp/time.txt" >&2; exit 1; }
load1=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$tmp" "$1" "$load0" "$load1" <<'PY'
import json, re, sys
tmp, scene, load0, load1 = sys.argv[1:]
t = open(f"{tmp}/time.txt").read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1).split(":")
secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
s = json.load(open(f"{tmp}/out/summary.json"))
st, mem = s["stage_seconds"], s["memory"]
print(f"Load average (1, 5, 15 min) before: {load0}; after: {load1}.\n")
print("| scene | nodes | wall s | bodies s | solve s | of which condensation s | output s | peak MB | estimate MB (early, refined) | LCP rows | linear solver |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
nodes = sum(b["nodes"] for b in s["bodies"])
solvers = "; ".join(
    f"{l['body']}: {l['method']}"
    + (f", {l['iterations']} iterations, residual {l['relative_residual']:.1e}, condition {l['condition_estimate']:.0f}"
       if "iterations" in l else "")
    + f", factor {l['factor_nnz']:.3e} entries"
    for l in s["linear_solver"])
solve = st["factorisation"] + st["pairs"] + st["condensation"] + st["steps"]
print(f"| {scene} | {nodes} | {secs:.1f} | {st['bodies']:.1f} | {solve:.1f} | {st['condensation']:.1f} | "
      f"{st['output']:.1f} | {rss:.0f} | {mem['initial_estimate_bytes'] / 1e6:.0f}, {mem['estimate_bytes'] / 1e6:.0f} | "
      f"{s.get('lcp_rows', 0)} | {solvers} |")
PY
