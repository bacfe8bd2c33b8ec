#!/usr/bin/env bash
# Installs what is missing, then configures and builds panto.
#   scripts/build.sh [--sanitize]     (build dir: build/, or build-asan/ with --sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"
build_dir=build
args=(-DCMAKE_BUILD_TYPE=Release)
if [[ "${1:-}" == "--sanitize" ]]; then
  build_dir=build-asan
  args=(-DCMAKE_BUILD_TYPE=Debug -DPANTO_SANITIZE=ON -DPANTO_BUILD_BENCH=OFF)
fi
cmake -S . -B "$build_dir" -G Ninja "${args[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
echo "$build_dir"
