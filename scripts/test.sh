#!/usr/bin/env bash
# The README's test command: set up, build, then run every suite (C++ through ctest, the module
# under pytest, and the Blender tests), all registered with ctest.
#
# scripts/test.sh --sanitize [gtest args] instead builds the C++ suite alone with AddressSanitizer
# and UndefinedBehaviorSanitizer into build-sanitize/ and runs it; any finding fails it. It is
# not part of the default run nor of .ci/run: the suite itself runs about as fast instrumented
# (47 s), but its own instrumented build took 13 minutes on the shared 2-core machine, which with
# the default build and run (about 15) is past the 20-minute budget.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLUTTER_PYTHON=OFF -DCLUTTER_BENCH=OFF \
    -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > build-sanitize.log 2>&1 ||
    { cat build-sanitize.log; exit 1; }
  rm -f build-sanitize.log
  cmake --build build-sanitize -j"${CLUTTER_JOBS:-2}" --target clutter_tests
  # Leaks are checked (ODE's per-thread data, allocated once per thread, is its own: suppressed).
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  exec build-sanitize/tests/cpp/clutter_tests "$@"
fi
scripts/build.sh
cd build
ctest --output-on-failure "$@"
