#!/usr/bin/env bash
# GPU machine only. GPU proof and figures, run there from the repository root:
#   scripts/device/gpu-check.sh [BIN_DIR] [-- oc_figures flags]
# BIN_DIR holds octocloud, oc_gpu_tests and oc_figures (a build folder, or .device/ staged here by
# scripts/device/stage.sh). Prints a summary; writes logs and images to $OUT (or ./gpu-out).
set -uo pipefail
bin=${1:-.device}
shift || true
[ "${1:-}" = "--" ] && shift
out=${OUT:-$PWD/gpu-out}
mkdir -p "$out"
export LD_LIBRARY_PATH="$bin/lib:${LD_LIBRARY_PATH:-}"
export OCTOCLOUD_ASSETS="$PWD/assets"
export OCTOCLOUD_TEST_DATA="$PWD/tests/data"
summary=()
step() {  # step NAME COMMAND...: runs, logs, records pass/fail
  local name=$1
  shift
  echo "=== $name: $*"
  local limit=${STEP_LIMIT:-150}
  [ "$name" = gpu-tests ] && limit=${GPU_TESTS_LIMIT:-300}
  if timeout -k 5 "$limit" "$@" >"$out/$name.log" 2>&1; then
    summary+=("PASS  $name")
  else
    summary+=("FAIL  $name (see $name.log)")
  fi
  tail -n 25 "$out/$name.log"
}
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
step gpu-tests "$bin/oc_gpu_tests"
# The GPU octree build's time on the full dragon (figures, not pass/fail; needs
# assets/dragon_vrip.ply.gz carried).
if [ -x "$bin/oc_gpu_build_bench" ] && [ -f assets/dragon_vrip.ply.gz ]; then
  step gpu-build-bench "$bin/oc_gpu_build_bench" --model assets/dragon_vrip.ply.gz --res 0.005,0.002,0.0014
  step gpu-build-bench-coverage "$bin/oc_gpu_build_bench" --model assets/dragon_vrip.ply.gz --res 0.005,0.002 --coverage --repeats 10
fi
san=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null || true)
if [ -n "$san" ]; then
  # The renderer with the GPU octree build (OC_OCTREE_BUILD=gpu: app/backend_octree.h) and with
  # the CPU builder.
  step memcheck-gpu-build env OC_OCTREE_BUILD=gpu "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --size 64x48 --spp 4 --out "$out/sanitizer-gpu-build.png"
  step memcheck-cpu-build env OC_OCTREE_BUILD=cpu "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --size 64x48 --spp 4 --out "$out/sanitizer-cpu-build.png"
  step memcheck "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --size 64x48 --spp 4 --out "$out/sanitizer.png"
  step memcheck-cache "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --light-cache on --size 64x48 --spp 4 --out "$out/sanitizer-cache.png"
  step memcheck-physical "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --scene assets/scenes/bunny-cloud.json --res 0.04 --size 64x48 --spp 4 --out "$out/sanitizer-physical.png"
  # The GPU octree build's kernels (shell, solid fill, coverage) under memcheck and racecheck.
  step memcheck-build "$san" --tool memcheck --error-exitcode 3 "$bin/oc_gpu_tests" --gtest_filter='GpuBuild.RebuildsAreRepeatable:GpuBuild.RefusesOverBudget'
  step racecheck-build "$san" --tool racecheck --error-exitcode 3 "$bin/oc_gpu_tests" --gtest_filter='GpuBuild.RebuildsAreRepeatable'
  step racecheck "$san" --tool racecheck --error-exitcode 3 "$bin/octocloud" render --backend cuda --size 32x24 --spp 2 --out "$out/racecheck.png"
else
  summary+=("SKIP  compute-sanitizer not found")
fi
step no-device env CUDA_VISIBLE_DEVICES= bash -c "! '$bin/octocloud' render --backend cuda --size 8x8 --spp 1 --out '$out/none.png'"
if [ $# -gt 0 ]; then
  step figures "$bin/oc_figures" --out-dir "$out" "$@"
  cat "$out/figures.log"
fi
echo
echo "=== summary"
printf '%s\n' "${summary[@]}"
