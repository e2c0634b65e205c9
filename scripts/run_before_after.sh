#!/usr/bin/env bash
# Two builds of `lcrpim` on the same scenes, interleaved (old, new, old,
# new, ... per scene and repetition), each run under /usr/bin/time -v:
# prints one markdown table of the wall time, the pairs' and the
# condensation's stage seconds, the peak RSS, the guard's estimates and their ratio to the peak,
# and the condensation path, with the load average before and after.
#
# Usage: scripts/run_before_after.sh [-r REPS] [-e VAR=VALUE] -o OLD_BIN [-n NEW_BIN] SCENE...
#   (default NEW_BIN target/release/lcrpim, REPS 2; -e sets VAR for the
#   old runs only, e.g. -e LCRPIM_CONDENSATION=ql -o target/release/lcrpim
#   compares one build's QL route with its default)
# Example (docs/scale.md, goal 3): a build of commit 1e702cc as OLD_BIN,
#   scripts/run_before_after.sh -o /tmp/lcrpim-1e702cc \
#     benches/block-friction-2000.toml benches/block-friction-5000.toml
set -euo pipefail
cd "$(dirname "$0")/.."
old=""
new=target/release/lcrpim
reps=2
old_env=()
while getopts "r:o:n:e:" opt; do
  case $opt in
    r) reps=$OPTARG ;;
    e) old_env=("$OPTARG") ;;
    o) old=$OPTARG ;;
    n) new=$OPTARG ;;
    *) echo "usage: $0 [-r REPS] -o OLD_BIN [-n NEW_BIN] SCENE..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ -n "$old" ] && [ $# -ge 1 ] || { echo "usage: $0 [-r REPS] [-e VAR=VALUE] -o OLD_BIN [-n NEW_BIN] SCENE..." >&2; exit 2; }
[ -x "$old" ] || { echo "$0: $old is not an executable" >&2; exit 2; }
[ -x "$new" ] || cargo build --release --locked -q
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
runs="$tmp/runs.txt"
: > "$runs"
for scene in "$@"; do
  for r in $(seq 1 "$reps"); do
    for which in old new; do
      bin=$old
      envs=("${old_env[@]}")
      [ "$which" = new ] && { bin=$new; envs=(); }
      out="$tmp/$which-$r"
      rm -rf "$out"
      env "${envs[@]}" /usr/bin/time -v "$bin" run "$scene" --out "$out" --quiet 2> "$tmp/time.txt" > /dev/null \
        || { cat "$tmp/time.txt" >&2; exit 1; }
      python3 - "$tmp/time.txt" "$out/summary.json" "$scene" "$which" "$r" >> "$runs" <<'PY'
import json, re, sys
time_txt, summary, scene, which, rep = sys.argv[1:]
t = open(time_txt).read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1).split(":")
secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
s = json.load(open(summary))
st, mem = s["stage_seconds"], s["memory"]
refined = mem["estimate_bytes"] / 1e6
print(f"| {scene} | {which} | {rep} | {secs:.1f} | {st['pairs']:.1f} | {st['condensation']:.1f} | {st['steps']:.1f} | "
      f"{rss:.0f} | {mem['initial_estimate_bytes'] / 1e6:.0f}, {refined:.0f} | {refined / rss:.2f} | "
      f"{s.get('condensation_path')} |")
PY
    done
  done
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
echo "Load average (1, 5, 15 min) before: $load0; after: $load1. old: ${old_env[*]} $old, new: $new."
echo
echo "| scene | build | run | wall s | pairs s | condensation s | steps s | peak MB | estimate MB (early, refined) | refined / peak | condensation path |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
cat "$runs"
