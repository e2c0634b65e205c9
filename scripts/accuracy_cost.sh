#!/bin/sh
# What accuracy costs in time: our methods and Siconos' (lexicolemke, PGS) on
# the same problems, interleaved problem size by problem size, merged into one
# table (stdout), CSV and log-log SVG plot (OUT/accuracy_cost.{csv,svg}); then
# our mixed and boxed LCP solvers against Siconos' MLCP solvers on the Siconos
# MLCP and relay files (lcp/tests/data/{mlcp,relay}, OUT/mlcp_siconos.csv,
# scripts/mlcp_siconos_time.py); the tables of all of it, with the load
# average over the run (OUT/loadavg.csv), in OUT/tables.md
# (scripts/accuracy_cost_tables.py).
#
#   scripts/accuracy_cost.sh                     # n = 100 500 1000 2000 + contact LCPs
#   SIZES="50 100" REPS=1 scripts/accuracy_cost.sh --quick
#
# Environment: SIZES (default "100 500 1000 2000"), REPS (3), MLCP_REPS (21:
# the MLCP files take microseconds), OUT
# (out/accuracy_cost), LCPS (a directory of Siconos files; default: dump the
# bundled contact scenes and benches/block-friction-large.toml into
# OUT/lcps with `lcrpim run SCENE --dump-lcp`), SICONOS (0 skips Siconos).
# Siconos needs `apt-get install -y python3-siconos` (/usr/bin/python3); it is
# a benchmark, not part of CI.
set -eu
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${OUT:-$ROOT/out/accuracy_cost}
SIZES=${SIZES:-100 500 1000 2000}
REPS=${REPS:-3}
MLCP_REPS=${MLCP_REPS:-21}
SICONOS=${SICONOS:-1}
if [ "${1:-}" = "--quick" ]; then SIZES=${SIZES_QUICK:-50 100}; REPS=1; MLCP_REPS=5; fi
mkdir -p "$OUT"
rm -f "$OUT"/*.csv
echo "stage,time_utc,load1,load5,load15" > "$OUT/loadavg.csv"
load() { # stage
  echo "$1,$(date -u +%H:%M:%S),$(cut -d' ' -f1-3 /proc/loadavg | tr ' ' ',')" >> "$OUT/loadavg.csv"
}
load start
bench() { LCP_BENCH_OUT=$OUT LCP_BENCH_REPS=$REPS cargo bench -q -p lcpsolve --bench accuracy_cost; }
siconos() { # tag files...
  tag=$1; shift
  [ "$SICONOS" = 0 ] && return 0
  /usr/bin/python3 scripts/siconos_time.py --header --reps "$REPS" "$@" > "$OUT/siconos-lemke-$tag.csv"
  /usr/bin/python3 scripts/siconos_time.py --header --reps "$REPS" --method pgs "$@" > "$OUT/siconos-pgs-$tag.csv"
}
for n in $SIZES; do
  echo "== n = $n" >&2
  load "n$n"
  LCP_BENCH_SIZES=$n LCP_BENCH_TAG=n$n bench > /dev/null
  siconos "n$n" "$OUT"/problems/*_n"$n".dat
done
LCPS=${LCPS:-}
if [ -z "$LCPS" ]; then
  LCPS=$OUT/lcps
  cargo build -q --release
  for s in block-frictionless hertz three-bodies plate-hole-sandwich; do
    ./target/release/lcrpim run "scenes/$s.toml" --out "$OUT/runs/$s" --force --quiet --dump-lcp "$LCPS/$s"
  done
  ./target/release/lcrpim run benches/block-friction-large.toml --out "$OUT/runs/large" --force --quiet --dump-lcp "$LCPS/block-friction-large"
fi
echo "== files in $LCPS" >&2
load files
LCP_BENCH_SIZES= LCP_BENCH_FILES=$LCPS LCP_BENCH_TAG=files bench > /dev/null
siconos files $(find "$LCPS" -name '*.dat' | sort)
echo "== MLCP and relay files" >&2
load mlcp
cargo build -q --release -p lcpsolve --example mlcp_time
ours_only=; [ "$SICONOS" = 0 ] && ours_only=--ours-only
PY=/usr/bin/python3; [ "$SICONOS" = 0 ] && PY=python3
$PY scripts/mlcp_siconos_time.py --reps "$MLCP_REPS" $ours_only \
  lcp/tests/data/mlcp/*.dat lcp/tests/data/relay/*.dat > "$OUT/mlcp_siconos.csv"
load end
LCP_BENCH_OUT=$OUT LCP_BENCH_MERGE=1 cargo bench -q -p lcpsolve --bench accuracy_cost
python3 scripts/accuracy_cost_tables.py "$OUT/accuracy_cost.csv" "$OUT/mlcp_siconos.csv" "$OUT/loadavg.csv" > "$OUT/tables.md"
echo "tables: $OUT/tables.md" >&2
