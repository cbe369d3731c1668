#!/usr/bin/env bash
# The README's test command: sets the machine up (scripts/setup.sh), configures and builds
# build/ and runs the whole test suite. Exits non-zero if any step or any test fails.
#
# Usage: bash scripts/test.sh [CMAKE_ARGS...]
#   e.g. bash scripts/test.sh -DKokkos_ROOT=$HOME/kokkos-cuda
# Environment: PFSPH_BUILD_DIR (default build), PFSPH_JOBS (default nproc), and those of
# scripts/setup.sh (PFSPH_CACHE, Kokkos_ROOT).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=${PFSPH_BUILD_DIR:-build}
jobs=${PFSPH_JOBS:-$(nproc 2>/dev/null || echo 2)}

bash scripts/setup.sh --configure "$build" "$@"
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure --no-tests=error -j "$jobs"
