#!/bin/sh
# The fuzz campaign of the Fuzzing section of docs/testing.md: at low priority (nice 19,
# idle CPU only), the five targets in parallel for SECS each (default 720 s):
# an hour of fuzzing in all. Logs in LOGDIR (default /tmp), corpora in fuzz/corpus/<target>,
# crashes in fuzz/artifacts/<target>. Needs cargo-fuzz and a nightly toolchain.
set -eu
cd "$(dirname "$0")/../fuzz"
LOGDIR=${LOGDIR:-/tmp}
SECS=${SECS:-720}
cargo +nightly fuzz build
run() { # target seconds extra-args...
  t=$1; s=$2; shift 2
  mkdir -p "corpus/$t"
  seeds=""
  [ -d "corpus-seed/$t" ] && seeds="corpus-seed/$t"
  nice -n 19 cargo +nightly fuzz run "$t" "corpus/$t" $seeds -- \
    -max_total_time="$s" -print_final_stats=1 "$@" > "$LOGDIR/fuzz-$t.log" 2>&1 || true
}
run solve_lcp "$SECS" &
run lemke "$SECS" &
run dantzig "$SECS" &
run scene "$SECS" -max_len=4096 &
run parse "$SECS" -max_len=2048 &
wait
for t in solve_lcp lemke dantzig scene parse; do
  echo "== $t: $(ls "corpus/$t" | wc -l) corpus files, $(ls "artifacts/$t" 2>/dev/null | wc -l) artifacts"
  grep -E '^#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::peak_rss' "$LOGDIR/fuzz-$t.log" | tail -3
done
