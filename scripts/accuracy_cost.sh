#!/bin/sh
# What accuracy costs in time: our methods and Siconos' (lexicolemke, PGS) on
# the same problems, interleaved problem size by problem size, merged into one
# table (stdout), CSV and log-log SVG plot (OUT/accuracy_cost.{csv,svg}).
#
#   scripts/accuracy_cost.sh                     # n = 100 500 1000 2000 + contact LCPs
#   SIZES="50 100" REPS=1 scripts/accuracy_cost.sh --quick
#
# Environment: SIZES (default "100 500 1000 2000"), REPS (3), OUT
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
SICONOS=${SICONOS:-1}
if [ "${1:-}" = "--quick" ]; then SIZES=${SIZES_QUICK:-50 100}; REPS=1; fi
mkdir -p "$OUT"
rm -f "$OUT"/*.csv
bench() { LCP_BENCH_OUT=$OUT LCP_BENCH_REPS=$REPS cargo bench -q -p lcpsolve --bench accuracy_cost; }
siconos() { # tag files...
  tag=$1; shift
  [ "$SICONOS" = 0 ] && return 0
  /usr/bin/python3 scripts/siconos_time.py --header --reps "$REPS" "$@" > "$OUT/siconos-lemke-$tag.csv"
  /usr/bin/python3 scripts/siconos_time.py --header --reps "$REPS" --method pgs "$@" > "$OUT/siconos-pgs-$tag.csv"
}
for n in $SIZES; do
  echo "== n = $n" >&2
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
LCP_BENCH_SIZES= LCP_BENCH_FILES=$LCPS LCP_BENCH_TAG=files bench > /dev/null
siconos files $(find "$LCPS" -name '*.dat' | sort)
LCP_BENCH_OUT=$OUT LCP_BENCH_MERGE=1 cargo bench -q -p lcpsolve --bench accuracy_cost
