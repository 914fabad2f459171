#!/usr/bin/env bash
# The one test command (design.md section 7): installs what is missing, checks the formatting
# (scripts/format.sh --check), builds Release, runs
# ctest (labels unit, mpi, verification; "long" and "known_failure" are excluded), then builds the unit tests with
# ASan+UBSan and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
start=$(date +%s)

echo "== clang-format check"
scripts/format.sh --check

echo "== Release build"
scripts/build.sh build
echo "== ctest (unit, mpi, verification; not long, not known_failure)"
(cd build && ctest --output-on-failure -j2 -LE "long|known_failure" --timeout 600)

echo "== sanitizer build (ASan+UBSan) of the unit tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCSPH_SANITIZE=ON -DCSPH_CHECKED=ON >/dev/null
cmake --build build-asan -j"$(nproc)" --target csph_unit_tests
(cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j2 -L unit --timeout 600)
echo "test.sh: all passed in $(( $(date +%s) - start )) s"
