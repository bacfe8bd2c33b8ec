#!/usr/bin/env bash
# Installs, builds, and runs the test suite (ctest).
#   scripts/test.sh [--sanitize]     (--sanitize: the whole suite under ASan + UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(./scripts/build.sh "$@" | tail -n 1)
if [[ "${1:-}" != "--sanitize" ]]; then
  exec ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
fi
# Sanitized: leaks checked with full malloc stacks. The GL tests run without the leak check
# (Mesa and LLVM keep theirs, from stacks too deep to unwind at every allocation).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:fast_unwind_on_malloc=0" \
  ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" --timeout 3000 -LE render
ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -L render
