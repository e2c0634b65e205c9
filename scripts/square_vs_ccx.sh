#!/usr/bin/env bash
# Our elastic solve against CalculiX on the plain elastic square of
# benches/elastic_stages.rs: unit square, regular M x M nodes, left edge
# clamped, uniform traction (1, 0) on the right edge, plane stress, E = 100,
# nu = 0.3, the scene defaults (RPIM alpha_s 2.5, alpha_c 0.1, q 1.05,
# subcell_weight 0.1; `lcrpim run` picks its linear solver, `auto`); CalculiX solves CPS4 elements on
# the same nodes (scripts/ccx/square.py; a different discretisation, so the
# displacements differ by the discretisation errors of both). For each M the
# two run interleaved REPS times, each under /usr/bin/time -v; prints a
# markdown table of median wall times, peak RSS, max |u| of each, and the
# largest nodal |u_ours - u_ccx| over all nodes (matched by coordinates)
# relative to ccx's max |u|, our linear_solver from summary.json, ccx's
# thread count, and the load average before and after.
#
# Usage: scripts/square_vs_ccx.sh [-r REPS] [-b BIN] M ...
#   default REPS 3, BIN target/release/lcrpim. EXTRA_TOML (if set) is
#   appended to our scene, which ends in [analysis]: bare keys go there
#   (EXTRA_TOML='linear_solver = "iterative"'), tables may follow; it cannot
#   repeat the keys or tables written here. Our VTK output is off (ccx only
#   writes its .dat). ccx gets every core, as ours does (OMP_NUM_THREADS and
#   CCX_NPROC_EQUATION_SOLVER default to nproc; the table says how many its
#   solver used).
set -euo pipefail
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-$(nproc)}"
export CCX_NPROC_EQUATION_SOLVER="${CCX_NPROC_EQUATION_SOLVER:-$(nproc)}"
cd "$(dirname "$0")/.."
reps=3
bin=target/release/lcrpim
while getopts "r:b:" opt; do
  case $opt in
    r) reps=$OPTARG ;;
    b) bin=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 0 ] && { echo "usage: $0 [-r REPS] [-b BIN] M ..." >&2; exit 2; }
command -v ccx > /dev/null || { echo "ccx not found: apt-get install -y calculix-ccx" >&2; exit 1; }
[ -x "$bin" ] || { echo "no binary $bin (cargo build --release, or -b BIN)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows="$tmp/rows.tsv"
: > "$rows"
for m in "$@"; do
  cat > "$tmp/square$m.toml" <<EOF
[rpim]
alpha_s = 2.5
alpha_c = 0.1
q = 1.05

[output]
vtk = false

[[body]]
name = "square"
material = { E = 100.0, nu = 0.3 }

[body.geometry]
shape = "rectangle"
origin = [0.0, 0.0]
width = 1.0
height = 1.0
nx = $m
ny = $m

[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0

[[body.load]]
edge = "right"
traction = [1.0, 0.0]

[analysis]
plane = "plane_stress"
EOF
  [ -n "${EXTRA_TOML:-}" ] && printf '\n%s\n' "$EXTRA_TOML" >> "$tmp/square$m.toml"
  mkdir -p "$tmp/ccx$m"
  python3 scripts/ccx/square.py "$m" "$tmp/ccx$m/square.inp"
done
# Wall seconds and peak RSS (bytes) of a /usr/bin/time -v log.
time_v() {
  python3 - "$1" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1).split(":")
secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
print(secs, int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) * 1024, sep="\t")
PY
}
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for rep in $(seq "$reps"); do
  for m in "$@"; do
    /usr/bin/time -v "$bin" run "$tmp/square$m.toml" --out "$tmp/out$m" --quiet \
      2> "$tmp/time.txt" > /dev/null || { cat "$tmp/time.txt" >&2; exit 1; }
    printf 'ours\t%s\t%s\n' "$m" "$(time_v "$tmp/time.txt")" >> "$rows"
    (cd "$tmp/ccx$m" && /usr/bin/time -v ccx -i square > ccx.log 2> "$tmp/time.txt") \
      || { tail -20 "$tmp/ccx$m/ccx.log" >&2; exit 1; }
    grep -q '\*ERROR' "$tmp/ccx$m/ccx.log" && { grep -A3 '\*ERROR' "$tmp/ccx$m/ccx.log" >&2; exit 1; }
    printf 'ccx\t%s\t%s\n' "$m" "$(time_v "$tmp/time.txt")" >> "$rows"
  done
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$tmp" "$rows" "$load0" "$load1" "$reps" "$@" <<'PY'
import csv, json, math, re, statistics as st, sys
sys.path.insert(0, "scripts/ccx")
from square import read_dat
tmp, rows, load0, load1, reps, *ms = sys.argv[1:]
runs = {}
for w, m, secs, rss in (l.split("\t") for l in open(rows).read().split("\n") if l):
    runs.setdefault((w, int(m)), []).append((float(secs), int(rss)))
print(f"Load average (1, 5, 15 min) before: {load0}; after: {load1}; "
      f"{reps} interleaved runs per cell, medians.\n")
print("| M | nodes | ours s | ours peak MB | ccx s | ccx peak MB | ours / ccx time | max abs u ours | "
      "max abs u ccx | rel. diff max abs u | max nodal diff / max abs u | our linear_solver |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
threads = set()
for m in map(int, ms):
    d = f"{tmp}/ccx{m}"
    threads |= set(re.findall(r"Using up to (\d+) cpu\(s\) for spooles", open(f"{d}/ccx.log").read()))
    ccx = read_dat(f"{d}/square.dat")
    ours = {}
    for r in csv.DictReader(open(f"{tmp}/out{m}/nodes.csv")):
        key = (round(float(r["x"]) * (m - 1)), round(float(r["y"]) * (m - 1)))
        ours[key] = (float(r["ux"]), float(r["uy"]))
    pairs = [(ours[i, j], ccx[j * m + i + 1]) for j in range(m) for i in range(m)
             if (i, j) in ours and j * m + i + 1 in ccx]
    assert len(pairs) == m * m == len(ours) == len(ccx), (m, len(pairs), len(ours), len(ccx))
    umax_o = max(math.hypot(*a) for a, _ in pairs)
    umax_c = max(math.hypot(*b) for _, b in pairs)
    diff = max(math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in pairs)
    ls = json.load(open(f"{tmp}/out{m}/summary.json")).get("linear_solver") or [{}]
    solver = "/".join(str(ls[0][k]) for k in ("method", "factor", "ordering") if k in ls[0])
    if "iterations" in ls[0]:
        solver += f", {ls[0]['iterations']} it., res. {ls[0].get('relative_residual', float('nan')):.1e}"
    (to, ro), (tc, rc) = [(st.median(s for s, _ in runs[w, m]), st.median(r for _, r in runs[w, m]))
                          for w in ("ours", "ccx")]
    print(f"| {m} | {m * m} | {to:.2f} | {ro / 1e6:.0f} | {tc:.2f} | {rc / 1e6:.0f} | {to / tc:.2f} | "
          f"{umax_o:.6e} | {umax_c:.6e} | {(umax_o - umax_c) / umax_c:+.2e} | {diff / umax_c:.2e} | {solver} |")
print(f"\nccx (SPOOLES) threads: {', '.join(sorted(threads)) or '?'}; "
      "max abs u = largest nodal |(ux, uy)|; diffs relative to ccx's max abs u.")
PY
