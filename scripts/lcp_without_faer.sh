#!/usr/bin/env bash
# What lcpsolve's `faer` feature buys: the pivoting benchmark
# (lcp/benches/pivoting.rs, block pivoting and `auto`, Lemke as the common
# yardstick) built with the default features and without faer (the crate's
# own unblocked factorisations, `lcp/src/factor.rs`), the two binaries run
# alternately ROUNDS times; prints each run's table and the medians of
# bpp's and auto's times per build and their ratio.
# Usage: scripts/lcp_without_faer.sh [ROUNDS] [SIZES]   (default 3, 200,500,1000)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
sizes=${2:-200,500,1000}
build() {
  cargo bench -p lcpsolve --bench pivoting --locked "$@" --no-run --message-format=json 2>/dev/null |
    python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "pivoting" and m.get("executable"):
        print(m["executable"])'
}
with=$(build)
without=$(build --no-default-features --features nalgebra)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$rounds"); do
  for b in with without; do
    bin=$with
    [ "$b" = without ] && bin=$without
    LCP_BENCH_SIZES=$sizes LCP_BENCH_REPS=1 LCP_BENCH_SOLVERS=bpp,auto "$bin" --bench |
      awk -F' [|] ' -v b="$b" '$3 == "bpp" || $3 ~ /^auto/ { sub(/^[|] /, "", $1); print b, $1, $2, $3, $5 }' >> "$tmp/times"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$tmp/times" <<'PY'
import statistics, sys
from collections import defaultdict
t = defaultdict(list)
for line in open(sys.argv[1]):
    b, fam, n, solver, ms = line.split()
    t[(fam, int(n), solver.split(":")[0], b)].append(float(ms))
print("| family | n | method | with faer ms | without faer ms | without / with |")
print("|---|---|---|---|---|---|")
for fam, n, solver in sorted({k[:3] for k in t}, key=lambda k: (k[0], k[1], k[2])):
    a = statistics.median(t[(fam, n, solver, "with")])
    b = statistics.median(t[(fam, n, solver, "without")])
    print(f"| {fam} | {n} | {solver} | {a:.2f} | {b:.2f} | {b / a:.1f} |")
PY
