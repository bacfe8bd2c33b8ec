#!/usr/bin/env bash
# Installs, builds, and runs the main job on its default case: the paper's Table 2 study
# (pan-head mass sweep at 300 km/h, compared with the paper and Pombo & Ambrósio 2012).
#   scripts/run.sh [CASE.toml] [RUN_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh >/dev/null
case_file=${1:-studies/pombo2012_table2/case.toml}
run_dir=${2:-runs/$(basename "$(dirname "$case_file")")}
./build/app/panto run "$case_file" --out "$run_dir" --force   # the main job replaces its last run
