#!/usr/bin/env bash
# Installs, builds, and runs the test suite (ctest).
#   scripts/test.sh [--sanitize]     (--sanitize: the whole suite under ASan + UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=$(./scripts/build.sh "$@" | tail -n 1)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# full stacks at malloc, so the suppressions (third-party start-up allocations) can match
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:fast_unwind_on_malloc=0}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
