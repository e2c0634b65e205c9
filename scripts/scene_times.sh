#!/usr/bin/env bash
# Wall time of every bundled scene (scenes/*.toml and the scenes of
# scenes/paper/ but studies.toml) by two binaries, interleaved, medians of
# REPS runs each, with the detection passes of the new one's summary.json.
# Usage: scripts/scene_times.sh OLD_BIN NEW_BIN [REPS]   (REPS default 3)
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1
new=$2
reps=${3:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "Load average (1, 5, 15 min) before: $(cut -d' ' -f1-3 /proc/loadavg); $reps interleaved runs per cell, medians."
echo
echo "| scene | old s | new s | new / old | detection passes (new, per step) |"
echo "|---|---|---|---|---|"
for s in scenes/*.toml scenes/paper/*.toml; do
  [ "$(basename "$s")" = studies.toml ] && continue
  to=() tn=()
  for _ in $(seq "$reps"); do
    for which in old new; do
      bin=$old; [ $which = new ] && bin=$new
      start=$(date +%s%N)
      "$bin" run "$s" --out "$tmp/$which" --quiet --force > /dev/null 2>&1
      t=$(( $(date +%s%N) - start ))
      if [ $which = old ]; then to+=("$t"); else tn+=("$t"); fi
    done
  done
  python3 - "$s" "$tmp/new/summary.json" "${to[*]}" "${tn[*]}" <<'PY'
import json, statistics, sys
name, summary, old, new = sys.argv[1:5]
o = statistics.median(map(float, old.split())) / 1e9
n = statistics.median(map(float, new.split())) / 1e9
passes = [st.get("detection_passes", 1) for st in json.load(open(summary)).get("steps", [])]
print(f"| {name} | {o:.2f} | {n:.2f} | {n / o:.2f} | {', '.join(map(str, passes)) or '-'} |")
PY
done
echo
echo "Load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
