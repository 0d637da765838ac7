#!/usr/bin/env bash
# Sanitizer and fuzz checks (run by scripts/test.sh; CPU only, no GPU needed), each in its own
# build folder, built with clang at -O1:
#   scripts/sanitize.sh asan   build-asan/: AddressSanitizer + UndefinedBehaviorSanitizer, no
#                              viewer; runs the unit and command-line tests, then each libFuzzer
#                              target (tests/fuzz) for FUZZ_SECONDS (default 15) from its seeds
#   scripts/sanitize.sh tsan   build-tsan/: ThreadSanitizer, with the viewer where GLFW is found;
#                              runs the viewer's background-builder tests, the light cache's
#                              (its builder thread, progressive levels, cancellation) and the CPU
#                              renderer (and octree builder) tests
# A finding fails the script: a sanitizer report, a leak (LeakSanitizer; only the system GL
# driver's leaks are suppressed, tests/sanitizers/lsan-gl-driver.supp), a fuzz crash (its input
# is left in build-asan/fuzz-artifacts/; add it to tests/fuzz/regressions/<target>/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
kind=${1:?usage: scripts/sanitize.sh asan|tsan}
cxx=${OC_SANITIZE_CXX:-clang++-14}
cc=${OC_SANITIZE_CC:-clang-14}
jobs=$(nproc)
common=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g"
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" -DOC_WITH_CUDA=OFF -DOC_WITH_BENCH=OFF)
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1
export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan-gl-driver.supp:print_suppressions=0
case "$kind" in
  asan)
    cmake -S . -B build-asan "${common[@]}" -DOC_WITH_VIEWER=OFF -DOC_SANITIZE=address,undefined -DOC_WITH_FUZZ=ON >/dev/null
    cmake --build build-asan -j "$jobs"
    ctest --test-dir build-asan -j "$jobs" --output-on-failure --timeout 900
    seconds=${FUZZ_SECONDS:-15}
    for t in obj ply ply_gz scene part; do
      "$root/scripts/fuzz.sh" "$t" "$seconds" build-asan
    done
    ;;
  tsan)
    cmake -S . -B build-tsan "${common[@]}" -DOC_SANITIZE=thread >/dev/null
    targets=(oc_unit_tests)
    if grep -q '^oc_viewer_tests' <(cmake --build build-tsan --target help 2>/dev/null | sed 's/: .*//'); then
      targets+=(oc_viewer_tests)
    fi
    cmake --build build-tsan -j "$jobs" --target "${targets[@]}"
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizers/tsan.supp"
    build-tsan/tests/oc_unit_tests --gtest_filter='Compositing.*:Cpu/BackendImage.*:Builder.*:LightCache*'
    if [ -x build-tsan/tests/oc_viewer_tests ]; then
      build-tsan/tests/oc_viewer_tests --gtest_filter='OctreeBuilderThread.*:ResolutionBudget.*'
    else
      echo "octocloud: no viewer in this build (GLFW, ImGui or glad missing): the builder-thread tests did not run under TSan"
    fi
    ;;
  *)
    echo "usage: scripts/sanitize.sh asan|tsan" >&2
    exit 2
    ;;
esac
