#!/usr/bin/env bash
# The project's test command: install dependencies, build, run the whole CTest suite, then build
# the same suite with AddressSanitizer + UndefinedBehaviorSanitizer and run its fast tests.
# Exits non-zero on any failure.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
JOBS=${JOBS:-$(nproc)}

bash scripts/setup-deps.sh

# Release optimisation with assertions kept on (no -DNDEBUG).
echo "== release build (assertions on) =="
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2" \
  -DLPVIMO_WERROR=ON
cmake --build build/release -j "$JOBS"
ctest --test-dir build/release --output-on-failure -j "$JOBS" --timeout 900

echo "== ASan + UBSan build =="
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" \
  -DLPVIMO_SANITIZE=ON -DLPVIMO_BUILD_EXAMPLES=OFF -DLPVIMO_BUILD_BENCH=OFF
cmake --build build/asan -j "$JOBS"
# Tests labelled `slow` (long real-data runs) are covered by the release run above.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j "$JOBS" -LE slow --timeout 900
echo "== all tests passed =="
