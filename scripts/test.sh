#!/usr/bin/env bash
# The whole test suite, from a fresh machine: install what is missing, then
#  1. release build with -Werror, every test (ctest);
#  2. AddressSanitizer + UndefinedBehaviorSanitizer build (with _GLIBCXX_ASSERTIONS), every test;
#  3. each parser's libFuzzer target for a short while (FUZZ_SECONDS, default 20);
#  4. another CMake project using navcore via find_package (install tree) and add_subdirectory;
#  5. clang-format check of every source file.
# .ci/run calls this. Set NAVCORE_SKIP_ASAN=1 / NAVCORE_SKIP_FUZZ=1 to skip steps locally.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
bash scripts/setup.sh
jobs=${NAVCORE_JOBS:-$(nproc)}
start=$(date +%s)
step() { echo; echo "== [$(( $(date +%s) - start ))s] $*"; }

step "release build (-Werror)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
step "release tests"
ctest --preset ci -j "$jobs"

if [ "${NAVCORE_SKIP_ASAN:-0}" != 1 ]; then
  step "asan+ubsan build (-Werror)"
  cmake --preset ci-asan >/dev/null
  cmake --build --preset ci-asan -j "$jobs"
  step "asan+ubsan tests"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --preset ci-asan -j "$jobs"
fi

if [ "${NAVCORE_SKIP_FUZZ:-0}" != 1 ] && [ -f scripts/fuzz.sh ]; then
  step "fuzzing the parsers (${FUZZ_SECONDS:-20} s each)"
  FUZZ_SECONDS=${FUZZ_SECONDS:-20} bash scripts/fuzz.sh
fi

step "install + find_package(navcore) from another project"
rm -rf build/install build/consumer
cmake --install build/ci --prefix build/install >/dev/null
cmake -S tests/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH="$root/build/install" >/dev/null
cmake --build build/consumer
./build/consumer/navcore_consumer
step "add_subdirectory(navcore) from another project"
rm -rf build/consumer-subdir
cmake -S tests/consumer -B build/consumer-subdir -G Ninja -DNAVCORE_SOURCE_DIR="$root" >/dev/null
cmake --build build/consumer-subdir
./build/consumer-subdir/navcore_consumer

step "clang-format check"
git ls-files '*.cpp' '*.h' | xargs clang-format-14 --dry-run --Werror

step "done"
