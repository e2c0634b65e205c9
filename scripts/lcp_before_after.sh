#!/bin/sh
# solve_lcp's wall time by two builds of lcrpim on the same LCP files,
# interleaved (old, new, old, new, ...), from `lcrpim lcp FILE --json`:
# `seconds` is the whole solve_lcp call (screens, equilibration, attempts,
# certification; not the reading of the file), and the chosen attempt's
# `seconds` (solve, unscaling, residual). Medians over REPS runs of each.
#
#   scripts/lcp_before_after.sh OLD_LCRPIM NEW_LCRPIM FILE...
#
# Environment: REPS (default 5).
set -eu
old=$1; new=$2; shift 2
REPS=${REPS:-5}
printf 'file\tn\tbuild\tmethod\tstatus\tcall_ms_median\tattempt_ms_median\n'
for f in "$@"; do
  tmp=$(mktemp)
  i=0
  while [ $i -lt "$REPS" ]; do
    for b in old new; do
      eval bin=\$$b
      printf '%s ' "$b" >> "$tmp"
      "$bin" lcp "$f" --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
a = [x for x in d["attempts"] if x["solver"] == d["solver"]][-1]
print(d["n"], d["solver"], d["status"], d["seconds"], a["seconds"])' >> "$tmp"
    done
    i=$((i + 1))
  done
  python3 - "$f" "$tmp" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[2])]
for b in ("old", "new"):
    r = [x for x in rows if x[0] == b]
    call = statistics.median(float(x[4]) for x in r) * 1e3
    att = statistics.median(float(x[5]) for x in r) * 1e3
    print(f"{sys.argv[1]}\t{r[0][1]}\t{b}\t{r[0][2]}\t{r[0][3]}\t{call:.3f}\t{att:.3f}")
PY
  rm -f "$tmp"
done
