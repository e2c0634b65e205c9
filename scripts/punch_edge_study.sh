#!/usr/bin/env bash
# The flat rigid punch towards its edge (issue 19, items 5 and 7), from
# scenes/paper/punch.toml:
#
#   graded   the block graded towards the punch edge (41 x 21 nodes,
#            refine = { point = [1, 2], spacing, growth }) for spacings
#            0.02 .. 0.005 and growth 0.25 and 1, with each pair scheme:
#            the edge pair's pressure ("peak") and where it is, the last
#            closed pair, any open pair between closed ones, or the error
#            of a run that fails its checks; and tributary against dual
#            pairs (largest |p_t / p_d - 1| up to x = 0.5, 0.8, 0.9);
#   uniform  the uniform grid at NX nodes across (default 81): oscillation
#            (RMS second difference over the mean) and largest error
#            against CalculiX n160 over x in [0.2, 0.5] and [0.2, 0.8], for
#            the default and with `[rpim] contact_subcell_weight = 1`
#            (WEIGHTS: the weights to run, default "default 1.0"; MU: the
#            friction coefficient, default 0, e.g. 50 to make every pair
#            stick).
#
# Usage: scripts/punch_edge_study.sh [graded|uniform] [NX]
#        WEIGHTS="default 0.25 0.5 0.75 1.0" MU=50 scripts/punch_edge_study.sh uniform
# Runs target/release/lcrpim (LCRPIM overrides); scratch files in $OUT
# (default a fresh temporary directory).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${LCRPIM:-target/release/lcrpim}
out=${OUT:-$(mktemp -d)}
mkdir -p "$out"
what=${1:-graded}
nx=${2:-81}

run() { # scene-file out-dir -> 0 when the run passes its checks
    rm -rf "$2"
    "$bin" run "$1" --out "$2" > "$2.log" 2>&1
}

graded() {
    for growth in 0.25 1.0; do
        for spacing in 0.02 0.015 0.0125 0.01 0.0075 0.005; do
            for scheme in tributary dual; do
                sed "s/nx = 81, ny = 41 }/nx = 41, ny = 21, refine = { point = [1.0, 2.0], spacing = $spacing, growth = $growth } }/; s/^mu = 0.0$/mu = 0.0\npairs = \"$scheme\"/" \
                    scenes/paper/punch.toml > "$out/$scheme.toml"
                if run "$out/$scheme.toml" "$out/$scheme"; then
                    python3 scripts/punch_profile.py edge "$out/$scheme/contact_punch_step1.csv" \
                        | sed "s/^/spacing $spacing, growth $growth, $scheme: /"
                else
                    echo "spacing $spacing, growth $growth, $scheme: FAILS: $(grep -m1 error "$out/$scheme.log" | cut -c1-300)"
                fi
            done
            if [ -f "$out/tributary/contact_punch_step1.csv" ] && [ -f "$out/dual/contact_punch_step1.csv" ]; then
                python3 scripts/punch_profile.py schemes "$out/tributary/contact_punch_step1.csv" \
                    "$out/dual/contact_punch_step1.csv" | sed "s/^/spacing $spacing, growth $growth: /"
            fi
        done
    done
}

uniform() {
    local ny=$(( (nx - 1) / 2 + 1 ))
    for weight in ${WEIGHTS:-default 1.0}; do
        sed "s/nx = 81, ny = 41/nx = $nx, ny = $ny/; s/^mu = 0.0$/mu = ${MU:-0.0}/" \
            tests/data/oscillation/punch.toml > "$out/u.toml"
        if [ "$weight" != default ]; then
            printf '\n[rpim]\ncontact_subcell_weight = %s\n' "$weight" >> "$out/u.toml"
        fi
        run "$out/u.toml" "$out/u"
        python3 scripts/punch_profile.py profile "$out/u/contact_punch_step1.csv" \
            | sed "s/^/$nx nodes across, mu ${MU:-0.0}, contact_subcell_weight $weight: /"
    done
}

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$what"
