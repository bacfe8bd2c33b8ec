#!/usr/bin/env bash
# Speed and accuracy of panto's hifi solver against OpenFOAM v1912 pimpleFoam (kOmegaSST) on
# the same grid, time step, correctors and schemes, one after the other on one core.
#   bench/openfoam/compare.sh [CASE.toml] [STEPS] [OUT_DIR] [key=value ...]
# STEPS counts steps of the case file's time step; a time-step override changes the count.
# Needs Debian's `openfoam` package (installed only for this comparison, never by the build).
# Writes OUT_DIR/compare.json: wall time per step and µs per cell-step of both, and Cd, Cl_rms,
# St of both when the run is long enough to shed.
set -euo pipefail
cd "$(dirname "$0")/../.."
case_file=${1:-studies/square_cylinder_lyn/case.toml}
steps=${2:-200}
out=${3:-runs/openfoam_compare}
shift $(( $# > 3 ? 3 : $# )) || true
extra=("$@")
[[ -f /usr/share/openfoam/etc/bashrc ]] || { echo "compare.sh: Debian's openfoam package is not installed (apt-get install openfoam)"; exit 2; }
dt=$(grep -E '^time_step_s' "$case_file" | head -1 | sed 's/.*= *//; s/ *#.*//')
end=$(python3 -c "print($steps * $dt)")
spin=$(python3 -c "print(0.5 * $steps * $dt)")
sets=(--set "solver.end_time_s=$end" --set "solver.spin_up_s=$spin" --set output.fields_every=0 --set output.checkpoint_every=0)
for s in "${extra[@]}"; do sets+=(--set "$s"); done
rm -rf "$out" && mkdir -p "$out"
build/bench/openfoam/export_openfoam "$case_file" "$out/openfoam" "${sets[@]}"
(
  cd "$out/openfoam"
  set +u; set --; source /usr/share/openfoam/etc/bashrc; set -u
  start=$(date +%s.%N)
  /usr/bin/time -f "%U" -o cpu_s pimpleFoam > log.pimpleFoam 2>&1
  stop=$(date +%s.%N)
  python3 -c "print($stop - $start)" > wall_s
)
panto_sets=()
for s in "${sets[@]}"; do [[ "$s" == --set ]] || panto_sets+=(--set "$s"); done
/usr/bin/time -f "%U" -o "$out/panto_cpu_s" build/app/panto run "$case_file" --out "$out/panto" -q "${panto_sets[@]}"
python3 - "$out" "$steps" <<'PY'
import json, sys, math
out, steps = sys.argv[1], int(sys.argv[2])
s = json.load(open(f"{out}/panto/summary.json"))
cells = s["timing"]["cells"]
of_wall = float(open(f"{out}/openfoam/wall_s").read())
of_cpu = float(open(f"{out}/openfoam/cpu_s").read().split()[-1])
panto_cpu = float(open(f"{out}/panto_cpu_s").read().split()[-1])
# OpenFOAM's force coefficients
import glob
f = sorted(glob.glob(f"{out}/openfoam/postProcessing/forceCoeffs/*/coefficient.dat") +
           glob.glob(f"{out}/openfoam/postProcessing/forceCoeffs/*/forceCoeffs.dat"))[0]
t, cd, cl = [], [], []
cols = None
for line in open(f):
    if line.startswith("#"):
        h = line[1:].split()
        if "Cd" in h: cols = h
        continue
    v = line.split()
    if cols: t.append(float(v[cols.index("Time")])); cd.append(float(v[cols.index("Cd")])); cl.append(float(v[cols.index("Cl")]))
half = len(t) // 2
cdm = sum(cd[half:]) / max(1, len(cd) - half)
clm = sum(cl[half:]) / max(1, len(cl) - half)
clr = math.sqrt(sum((x - clm) ** 2 for x in cl[half:]) / max(1, len(cl) - half))

def spectral_peak_Hz(x, dt):
    # The method of panto's summary (core/signal.h dominant_frequency_Hz): the peak of the
    # Hann-windowed amplitude spectrum of the mean-removed signal, zero-padded to at least 4x
    # its length, refined by a parabola through the three bins around it, searched from two
    # cycles per window up. Counting zero crossings instead is fragile: a lift signal with a
    # strong harmonic or modulation crosses its mean twice in some cycles.
    n = len(x)
    if n < 16: return 0.0
    m = sum(x) / n
    w = [(0.5 - 0.5 * math.cos(2 * math.pi * i / n)) * (x[i] - m) for i in range(n)]
    N = 1
    while N < 4 * n: N *= 2
    df = 1.0 / (N * dt)
    def amp(k):
        c = s = 0.0
        for i in range(n):
            a = 2 * math.pi * k * i / N
            c += w[i] * math.cos(a); s += w[i] * math.sin(a)
        return math.hypot(c, s)
    lo = max(1, int(math.ceil(2.0 / (n * dt) / df)))
    # every bin up to a quarter of the Nyquist rate, where shedding lives (a direct sum per bin)
    hi = N // 8
    amps = {k: amp(k) for k in range(lo - 1, hi + 2)}
    best = max(range(lo, hi + 1), key=lambda k: amps[k])
    a, b, c = amps[best - 1], amps[best], amps[best + 1]
    d = a - 2 * b + c
    shift = max(-0.5, min(0.5, 0.5 * (a - c) / d)) if d != 0 else 0.0
    return (best + shift) * df

of_dt = (t[-1] - t[0]) / max(1, len(t) - 1)
stride = max(1, int(round(0.05 / of_dt)))  # about 20 samples per D/U: far above shedding
# f D / U with panto's D/U (the same case), from its own St and frequency
body = s["forces"]["body"]
D_over_U = body["strouhal"] / body["shedding_frequency_Hz"] if body.get("shedding_frequency_Hz") else 0.0
of_st = spectral_peak_Hz(cl[half::stride], of_dt * stride) * D_over_U
steps = s["timing"]["steps"]  # after the overrides: both solvers ran this many steps
res = {
  "cells": cells, "steps": steps,
  "panto": {"wall_s": s["timing"]["wall_s"], "us_per_cell_step": s["timing"]["us_per_cell_step"],
            "cd_mean": s["forces"]["body"]["cd_mean"], "cl_rms": s["forces"]["body"]["cl_rms"],
            "strouhal": s["forces"]["body"]["strouhal"]},
  "openfoam": {"wall_s": of_wall, "us_per_cell_step": 1e6 * of_wall / (steps * cells), "cd_mean": cdm, "cl_rms": clr,
               "strouhal": of_st, "cpu_s": of_cpu},
}
if cdm and res["panto"]["cd_mean"]:
  res["difference"] = {"cd": res["panto"]["cd_mean"] / cdm - 1,
                       "strouhal": res["panto"]["strouhal"] / of_st - 1 if of_st > 0 else None}
res["panto"]["cpu_s_whole_process"] = panto_cpu
res["speedup"] = res["openfoam"]["wall_s"] / res["panto"]["wall_s"]
# CPU time of both whole processes (start-up included): robust when the machine is shared
res["speedup_cpu"] = of_cpu / panto_cpu
json.dump(res, open(f"{out}/compare.json", "w"), indent=2)
print(json.dumps(res, indent=2))
PY
