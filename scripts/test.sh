#!/usr/bin/env bash
# Builds and runs every test: a Release build, then an AddressSanitizer + UndefinedBehaviorSanitizer
# build, then the libFuzzer targets for a bounded time (scripts/fuzz.sh), then the formatting
# check. Installs what it needs first, TORCS included (best effort: the live TORCS test skips,
# saying so, where it cannot be installed).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --with-torcs
jobs=${MPCUE_JOBS:-2}
# The browser test's npm packages (tests/browser/package-lock.json; no browser download: it
# drives Debian's chromium).
npm ci --prefix tests/browser --no-audit --no-fund >/dev/null

echo "== Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

echo "== ASan/UBSan build and tests"
# -g1 (line tables: file:line in the sanitizers' reports) instead of -g: measured, full debug
# info doubles the compile time of the Eigen-heavy sources under ASan (116 s -> 57 s per file).
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DMPCUE_SANITIZE=ON -DMPCUE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j"$jobs"
# The live TORCS lap (real time, ~110 s) runs in the Release pass only: the server code it drives
# runs under the sanitizers in the loopback and soak tests.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -E '^LiveTorcs\.'

echo "== libFuzzer targets (clang build in build-fuzz; skipped with a message without clang)"
FUZZ_SECONDS=${MPCUE_FUZZ_SECONDS:-15} MPCUE_JOBS="$jobs" ./scripts/fuzz.sh

echo "== Format check"
./scripts/lint.sh --format-only
