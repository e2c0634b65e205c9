#!/usr/bin/env bash
# The paper block (scenes/paper/block.toml) with friction mu = 0.3 at
# NX x NY nodes, written to FILE: the scene of scripts/scale_bench.sh,
# scripts/threads_bench.sh and scripts/lcp_overhead.sh.
# Usage: scripts/frictional_block.sh NX NY FILE
set -euo pipefail
cd "$(dirname "$0")/.."
sed -e "s/nx = 21, ny = 21/nx = $1, ny = $2/" -e 's/^mu = 0.0$/mu = 0.3/' \
  scenes/paper/block.toml > "$3"
grep -q "mu = 0.3" "$3" && grep -q "nx = $1, ny = $2" "$3"
