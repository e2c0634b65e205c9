#!/bin/sh
# solve_lcp's own overhead (issue 22 goal 4), one run: lcp/benches/overhead.rs
# on the random families (n = 1000, 2000) and on contact LCPs dumped by
# `lcrpim run --dump-lcp` (the paper block with mu = 0.3 at 161 x 161 nodes:
# 481 rows, and at 321 x 21 nodes: 961 rows; benches/block-friction-large.toml:
# 2101 rows), problem by problem: our auto call, the time in its method,
# one faer LU of M, and (scripts/lcp_overhead_siconos.py) one numpy/LAPACK LU
# and Siconos' Lemke, PGS and PSOR on the same file. The table, with the load
# average over the run, goes to OUT/overhead.md and to stdout (everything
# else to stderr): `scripts/doc_table.py run docs/lcp-benchmarks.md overhead`
# writes it into the docs.
#
#   scripts/lcp_overhead.sh
#   SIZES=1000 REPS=3 SICONOS=0 scripts/lcp_overhead.sh
#
# Environment: SIZES (default 1000,2000), REPS (5), OUT (out/overhead), LCPS
# (a directory of Siconos files instead of the dumps), LCRPIM (the binary;
# default target/release/lcrpim, built if missing), SICONOS (0: ours only).
# Siconos: apt-get install -y python3-siconos. Where apt refuses it because the
# installed libcurl4 is newer than the archive's libcurl4-openssl-dev (a
# dependency of libhdf5-dev), pin both to the archive's version, e.g.
#   apt-get install -y --allow-downgrades python3-siconos \
#     libcurl4=7.88.1-10+deb12u14 libcurl4-openssl-dev=7.88.1-10+deb12u14
# (`apt-cache policy libcurl4-openssl-dev` gives the version).
set -eu
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${OUT:-$ROOT/out/overhead}
SIZES=${SIZES:-1000,2000}
REPS=${REPS:-5}
SICONOS=${SICONOS:-1}
mkdir -p "$OUT"
if [ -z "${LCPS:-}" ]; then
  LCPS=$OUT/lcps
  LCRPIM=${LCRPIM:-$ROOT/target/release/lcrpim}
  [ -x "$LCRPIM" ] || cargo build --release --bin lcrpim >&2
  mkdir -p "$OUT/scenes"
  for g in "161 161" "321 21"; do
    set -- $g
    scene=$OUT/scenes/block_mu03_$1x$2.toml
    scripts/frictional_block.sh "$1" "$2" "$scene"
    "$LCRPIM" run "$scene" --out "$OUT/runs/block_mu03_$1x$2" -q \
      --dump-lcp "$LCPS/block_mu03_$1x$2" >&2
  done
  "$LCRPIM" run benches/block-friction-large.toml --out "$OUT/runs/large" -q \
    --dump-lcp "$LCPS/block-friction-large" >&2
fi
LCP_BENCH_OUT=$OUT LCP_BENCH_SIZES=$SIZES LCP_BENCH_REPS=$REPS LCP_BENCH_FILES=$LCPS \
  LCP_BENCH_SICONOS=$SICONOS cargo bench -q -p lcpsolve --bench overhead >&2
cat "$OUT/overhead.md"
