#!/usr/bin/env bash
# Scale benchmark of the contact condensation (issue 22, goal 1): the paper
# block (scenes/paper/block.toml) with friction mu = 0.3 at n x n nodes,
# run by two binaries interleaved (old, new) REPS times per size; writes a
# table of medians (wall time, the stage times of summary.json) and the
# peak memory (/usr/bin/time -v), the growth exponents of the condensation
# and of the total between the smallest and the largest size, the
# condensation path and linear solver each run reported, and the load
# average before and after.
#
# Usage: scripts/scale_bench.sh [-r REPS] [-o OLD_BIN] [-n NEW_BIN] [n ...]
#   default sizes 41 81 161, REPS 3, OLD_BIN /tmp/lcrpim-old (a build of an
#   older commit; `none` to skip), NEW_BIN target/release/lcrpim.
#   OLD_BIN=env runs NEW_BIN with LCRPIM_CONDENSATION=multi_rhs
#   LCRPIM_CONTACT_ORDER=amd (the old path in the new binary).
set -euo pipefail
cd "$(dirname "$0")/.."
reps=3
old=/tmp/lcrpim-old
new=target/release/lcrpim
while getopts "r:o:n:" opt; do
  case $opt in
    r) reps=$OPTARG ;;
    o) old=$OPTARG ;;
    n) new=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(41 81 161)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows="$tmp/rows.tsv"
: > "$rows"
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for n in "${sizes[@]}"; do
  scripts/frictional_block.sh "$n" "$n" "$tmp/block$n.toml"
done
bins=(new)
[ "$old" != none ] && bins=(old new)
for rep in $(seq "$reps"); do
  for n in "${sizes[@]}"; do
    for which in "${bins[@]}"; do
      out="$tmp/out-$which-$n-$rep"
      envs=()
      if [ "$which" = old ]; then
        if [ "$old" = env ]; then
          bin=$new
          envs=(LCRPIM_CONDENSATION=multi_rhs LCRPIM_CONTACT_ORDER=amd)
        else
          bin=$old
        fi
      else
        bin=$new
      fi
      env "${envs[@]}" /usr/bin/time -v "$bin" run "$tmp/block$n.toml" --out "$out" --quiet \
        2> "$tmp/time.txt" > /dev/null
      python3 - "$which" "$n" "$out/summary.json" "$tmp/time.txt" >> "$rows" <<'PY'
import json, re, sys
which, n, summ, timef = sys.argv[1:]
t = open(timef).read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1).split(":")
secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) * 1024
d = json.load(open(summ))
s = d["stage_seconds"]
nodes = sum(b["nodes"] for b in d["bodies"])
path = d.get("condensation_path") or "multi_rhs (old binary)"
ls = d.get("linear_solver") or [{}]
solver = "/".join(str(ls[0].get(k, "?")) for k in ("factor", "ordering")) if ls[0] else "amd (old binary)"
print("\t".join(map(str, [which, n, nodes, d["lcp_rows"], secs, s["bodies"], s["factorisation"],
      s["condensation"], s["steps"], rss, d["memory"]["estimate_bytes"], path, solver])))
PY
    done
  done
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$rows" "$load0" "$load1" "$reps" <<'PY'
import math, statistics as st, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])]
groups = {}
for r in rows:
    groups.setdefault((r[0], int(r[1])), []).append(r)
print(f"Load average (1, 5, 15 min) before: {sys.argv[2]}; after: {sys.argv[3]}; "
      f"{sys.argv[4]} interleaved runs per cell, medians.\n")
print("| binary | n x n | nodes | LCP rows | total s | bodies s | factorisation s | condensation s | steps s | peak MB | estimate MB | estimate / peak | condensation path | factor / ordering |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
med = {}
for (which, n), rs in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0] != "old")):
    col = lambda i: st.median(float(r[i]) for r in rs)
    vals = [col(i) for i in range(4, 11)]
    med[(which, n)] = (int(rs[0][2]), vals)
    tot, bod, fac, con, stp, rss, est = vals
    print(f"| {which} | {n} | {rs[0][2]} | {rs[0][3]} | {tot:.2f} | {bod:.2f} | {fac:.2f} | {con:.3f} | {stp:.2f} | "
          f"{rss / 1e6:.0f} | {est / 1e6:.0f} | {est / rss:.2f} | {rs[0][11]} | {rs[0][12]} |")
print()
for which in ("old", "new"):
    ns = sorted(n for (w, n) in med if w == which)
    if len(ns) < 2:
        continue
    (a, va), (b, vb) = med[(which, ns[0])], med[(which, ns[-1])]
    e = lambda i: math.log(vb[i] / va[i]) / math.log(b / a) if va[i] > 0 and vb[i] > 0 else float("nan")
    print(f"- {which}: growth exponents from {a} to {b} nodes: total {e(0):.2f}, "
          f"factorisation {e(2):.2f}, condensation {e(3):.2f}, steps {e(4):.2f}, peak memory {e(5):.2f}")
PY
