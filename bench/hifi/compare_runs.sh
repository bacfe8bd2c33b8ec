#!/usr/bin/env bash
# Compares two panto binaries on the hifi benchmark cases by whole runs, alternating them
# ABBA (A B, then B A, ...) so that a drift of the machine's speed falls on both alike.
# Each run is `panto run` with bench_hifi's settings (100 steps, one thread, no output);
# the time is summary.json's timing.us_per_cell_step (the time loop's wall time).
#
#   bench/hifi/compare_runs.sh N BIN_A BIN_B [CASES]
#
# N repetitions; CASES from: sg (the single O-grid 256 × 129, fixed), rest (overset, spring,
# from rest), mov (the same started at 0.21 m/s), hv (overset, heaving), sub (spring from rest
# with sub-iterations); default "sg mov". Prints per case and binary the median, the minimum
# and every run, in µs per cell-step, and, with sg among the cases, each case's time over the
# single grid's of the same repetition and binary (median of those ratios: a drift of the
# machine's speed between repetitions, which moves the medians of the times by 10-30 %,
# cancels in it). Run from the repository root, nothing else running.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
N=$1 A=$2 B=$3 CASES=${4:-sg mov}
for bin in "$A" "$B"; do [ -x "$bin" ] || { echo "compare_runs.sh: BIN '$bin': not an executable" >&2; exit 2; }; done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
common=(--quiet --set solver.end_time_s=2 --set solver.spin_up_s=1 --set solver.threads=1
        --set output.fields_every=0 --set output.checkpoint_every=0)
spring=(--set 'motion.type="spring"' --set 'structure.name="body"' --set 'structure.dofs=["y"]'
        --set structure.mass_kg_per_m=7.854 --set 'structure.stiffness_N_per_m2=[8.961, 8.961]'
        --set 'structure.damping_Ns_per_m2=[0.3357, 0.3357]')
run_case() {  # binary case -> prints us_per_cell_step
  local bin=$1 c=$2 args
  case $c in
    sg) args=(studies/cylinder_re100/case.toml --set grid.cells_around=256 --set grid.cells_radial=129) ;;
    rest) args=(studies/cylinder_re100_overset/case.toml "${spring[@]}" --set coupling.max_iterations=1) ;;
    mov) args=(studies/cylinder_re100_overset/case.toml "${spring[@]}" --set coupling.max_iterations=1
               --set 'structure.initial_velocity_mps=[0.0, 0.2136]') ;;
    hv) args=(studies/cylinder_re100_overset/case.toml --set 'motion.type="harmonic"'
              --set 'motion.amplitude_m=[0.0, 0.2]' --set motion.frequency_Hz=0.17) ;;
    sub) args=(studies/cylinder_re100_overset/case.toml "${spring[@]}" --set coupling.max_iterations=6
               --set coupling.relative_tolerance=1e-4 --set coupling.tolerance_m=1e-7) ;;
    *) echo "compare_runs.sh: case '$c': expected one of sg rest mov hv sub" >&2; exit 2 ;;
  esac
  "$bin" run "${args[0]}" --out "$out/run" "${common[@]}" "${args[@]:1}" >/dev/null
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timing']['us_per_cell_step'])" "$out/run/summary.json"
}
for i in $(seq "$N"); do
  for c in $CASES; do
    if [ $((i % 2)) = 1 ]; then order=("$A" "$B"); else order=("$B" "$A"); fi
    for bin in "${order[@]}"; do echo "$c $bin $i $(run_case "$bin" "$c")"; done
  done
done | python3 -c "
import collections, statistics, sys
runs = collections.defaultdict(list)
rep = {}
for line in sys.stdin:
    case, binary, i, t = line.split()
    runs[(case, binary)].append(float(t))
    rep[(case, binary, i)] = float(t)
for (case, binary), t in sorted(runs.items()):
    print(f'{case} {binary}: median {statistics.median(t):.3f} min {min(t):.3f} us per cell-step;',
          ' '.join(f'{x:.3f}' for x in t))
for (case, binary), t in sorted(runs.items()):
    if case == 'sg': continue
    r = [v / rep[('sg', b, i)] for (c, b, i), v in rep.items() if c == case and b == binary and ('sg', b, i) in rep]
    if r:
        print(f'{case} {binary}: x single grid, median {statistics.median(r):.3f} (per repetition', ' '.join(f'{x:.2f}' for x in r) + ')')
"
