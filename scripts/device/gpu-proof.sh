#!/usr/bin/env bash
# GPU machine only. Everything of the GPU proof that fits one device call (issue 17), logs in
# $OUT/proof.tar.gz and a summary last:
#   1. scripts/device/gpu-check.sh: the GPU suite, compute-sanitizer memcheck/racecheck, the
#      GPU octree build's benchmark on the full dragon (carry assets/dragon_vrip.ply.gz)
#   2. oc_light_cache_bench --backend cuda: dragon r = 0.004, shell and solid, every level
#   3. the split renders on CUDA (tests/cli/split_merge_test.sh, OC_SPLIT_BACKEND=cuda)
#   4. bench/scaling.py --backend cuda (a short series unless SCALING_FULL=1)
#   5. the viewer's resolution-change latency (oc_res_change_bench): full dragon, shell and
#      solid, the GPU octree build against the CPU builder
#   6. the same on the 13.9 M-triangle dragon (scripts/make-big-dragon.py, made there)
#   7. scripts/same-images.sh on both backends: the reference scenes rendered by this build and
#      by a base build (BIN_DIR/base/octocloud.xz, `octocloud` of the commit before a change that
#      must keep every image; scripts/device/stage.sh BUILD .device BASE_BINARY puts it there)
#   8. oc_trav_bench: the traversal against NanoVDB on the three views (issue 19's figures)
#   9. the bunny and the bundled cloud at 1920x1080 with the CLI: samples a second, this build
#      against itself with row-order pixels and against the base build of step 7
#   f. oc_figures --figure8 --throughput (the report's figure 8 and the 1 spp passes; a reference
#      of FIG8_REF_SPP, default 4096, spp: enough for the times, the relMSE column is the CPU's)
#   r. the bundled cloud at 1920x1080 at each shadow-ray roulette bound of ROULETTE_BOUNDS
#      (default "0 4": off and the old default; the roulette's own gain, same binary, same card)
#   v. a volume model: the baked smoke (carry assets/smoke-0012.vdb) at 1920x1080, box and
#      linear interpolation, alternating, twice each
#   d. the beauty pass's designs at 1920x1080 (issue 20): the bundled cloud with the megakernel,
#      regenerating paths at each register cap (OC_CUDA_REGEN_REGS), and the wavefront (8 spp);
#      the bunny (report model) with the megakernel and regenerating paths; and, where ncu is
#      there, threads active per warp instruction of both designs on the cloud (640x360, 1 spp)
#   q. (instead of 1) the quick check: the GPU suite and one memcheck and racecheck render
#   here:  scripts/device/stage.sh build
#   there: scripts/device/gpu-proof.sh [BIN_DIR, default .device] [STEPS, default 1234]
set -uo pipefail
bin=${1:-.device}
steps=${2:-1234}
out=${OUT:-$PWD/gpu-out}
logs="$out/proof"
mkdir -p "$logs"
export LD_LIBRARY_PATH="$bin/lib:${LD_LIBRARY_PATH:-}"
export OCTOCLOUD_ASSETS="$PWD/assets"
export PATH="$PWD/$bin/bin:$PATH"
summary=()
# The whole script ends within BUDGET_S (default 560) seconds: each step's limit is cut to what
# is left, and a step with under 15 s left is skipped (said in the summary).
deadline=$(($(date +%s) + ${BUDGET_S:-560}))
run_step() {  # run_step NAME SECONDS COMMAND...: runs with a log and a time limit, records
  local name=$1 limit=$2 t0 rc left  # pass/fail and seconds
  shift 2
  left=$((deadline - $(date +%s)))
  if [ "$left" -lt 15 ]; then
    summary+=("SKIP  $name (out of time)")
    return
  fi
  [ "$limit" -gt "$left" ] && limit=$left
  t0=$(date +%s.%N)
  echo "=== $name: $*"
  timeout -k 5 "$limit" "$@" >"$logs/$name.log" 2>&1
  rc=$?
  summary+=("$( [ $rc -eq 0 ] && echo PASS || echo "FAIL($rc)")  $name  $(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f} s')")")
  tail -n 12 "$logs/$name.log"
}
nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.sm,clocks.max.sm --format=csv,noheader | tee "$logs/gpu.txt"
case $steps in *1*)
  OUT="$logs/check" run_step gpu-check "${CHECK_LIMIT:-380}" scripts/device/gpu-check.sh "$bin"
  grep -E "^(PASS|FAIL|SKIP) " "$logs/gpu-check.log" | sed 's/^/    check: /' >"$logs/check-summary.txt"
  ;;
esac
case $steps in *q*)
  run_step gpu-tests 240 env OCTOCLOUD_TEST_DATA="$PWD/tests/data" "$bin/oc_gpu_tests"
  grep -E "^\[  (PASSED|FAILED) |^\[  FAILED  \]" "$logs/gpu-tests.log" | sed 's/^/    gpu-tests: /' >"$logs/check-summary.txt"
  san=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null || true)
  if [ -n "$san" ]; then
    run_step memcheck 60 "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render --backend cuda \
      --size 64x48 --spp 4 --out "$logs/memcheck.png"
    run_step memcheck-physical 60 "$san" --tool memcheck --error-exitcode 3 "$bin/octocloud" render \
      --backend cuda --scene assets/scenes/bunny-cloud.json --res 0.04 --size 64x48 --spp 4 --out "$logs/memcheck-phys.png"
    run_step racecheck 60 "$san" --tool racecheck --error-exitcode 3 "$bin/octocloud" render --backend cuda \
      --size 32x24 --spp 2 --out "$logs/racecheck.png"
  fi
  ;;
esac
case $steps in *7*)
  if [ -f "$bin/base/octocloud.xz" ]; then
    python3 -c "import lzma,shutil,sys; shutil.copyfileobj(lzma.open(sys.argv[1]), open(sys.argv[2], 'wb'))" \
      "$bin/base/octocloud.xz" "$bin/base/octocloud" && chmod +x "$bin/base/octocloud"
    BACKENDS="cpu cuda" IMAGE_DIFF="$PWD/$bin/oc_image_diff" run_step same-images 120 scripts/same-images.sh "$PWD/$bin/base/octocloud" \
      "$PWD/$bin/octocloud" "$logs/same-images"
  else
    summary+=("SKIP  same-images (no $bin/base/octocloud.xz)")
  fi
  ;;
esac
case $steps in *2*)
  for fill in shell solid; do
    run_step "light-cache-$fill" 60 "$bin/oc_light_cache_bench" --backend cuda --model assets/dragon_vrip.ply.gz \
      --res 0.004 --fill "$fill" --samples 64 --ref-samples 1024 --repeats 5 --json "$logs/light-cache-$fill.json"
  done
  ;;
esac
case $steps in *5*)
  for fill in shell solid; do
    run_step "res-change-$fill-gpu" 90 "$bin/oc_res_change_bench" --backend cuda --fill "$fill" \
      --res 0.005,0.004,0.0035 --repeats 2
    run_step "res-change-$fill-cpu" 90 "$bin/oc_res_change_bench" --backend cuda --fill "$fill" \
      --res 0.005,0.004,0.0035 --repeats 1 --cpu-build
  done
  ;;
esac
case $steps in *3*)
  if ! parallel --version >/dev/null 2>&1; then
    echo "GNU parallel does not run here (carried in $bin/bin): the split test cannot run" | tee "$logs/split-merge-cuda.log"
    summary+=("FAIL  split-merge-cuda (no GNU parallel)")
  else
    OC_SPLIT_BACKEND=cuda run_step split-merge-cuda 90 bash tests/cli/split_merge_test.sh "$bin/octocloud" assets
  fi
  ;;
esac
case $steps in *4*)
  res=${SCALING_RES:-0.03,0.01,0.005,0.0025}
  [ "${SCALING_FULL:-0}" = 1 ] && res=0.03,0.02,0.014,0.01,0.007,0.005,0.0035,0.0025,0.0018,0.00125,0.0009
  PYTHONUNBUFFERED=1 run_step scaling-cuda "${SCALING_LIMIT:-100}" python3 bench/scaling.py --backend cuda --bin-dir "$bin" \
    --res "$res" --out-dir "$logs/scaling"
  ;;
esac
case $steps in *6*)
  big=/tmp/dragon-14m.ply
  run_step make-big-dragon 120 python3 scripts/make-big-dragon.py "$big"
  [ -f "$big" ] && run_step res-change-big-gpu 150 "$bin/oc_res_change_bench" --backend cuda --model "$big" \
    --fill shell --res 0.005,0.004,0.0035 --repeats 1
  ;;
esac
case $steps in *8*)
  run_step trav-bench 150 "$bin/oc_trav_bench" --json "$logs/trav.json"
  ;;
esac
case $steps in *f*)
  mkdir -p "$logs/figures"
  run_step figure8 200 "$bin/oc_figures" --backend cuda --figure8 --throughput --ref-spp "${FIG8_REF_SPP:-4096}" \
    --spp-list 10,100,1000 --out-dir "$logs/figures"
  ;;
esac
case $steps in *r*)
  # The shadow rays' Russian roulette bound (optical depth; 0: off) on the bundled cloud.
  for bound in ${ROULETTE_BOUNDS:-0 4}; do
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); d['cloud']['shadow_roulette']=float(sys.argv[3]); json.dump(d, open(sys.argv[2],'w'))" \
      assets/scenes/bunny-cloud.json assets/scenes/bunny-cloud-rr.json "$bound"
    run_step "bunny-cloud-rr$bound-1080p" 120 "$bin/octocloud" render --backend cuda --scene assets/scenes/bunny-cloud-rr.json \
      --size 1920x1080 --spp 64 --out "$logs/bunny-cloud-rr$bound-1080p.png" --stats "$logs/bunny-cloud-rr$bound-1080p-r.json"
  done
  rm -f assets/scenes/bunny-cloud-rr.json
  for f in "$logs"/*-1080p-r.json; do
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"{sys.argv[1].rsplit('/',1)[-1]}: {d['samples_per_second']/1e6:.2f} M samples/s, {d['render_seconds']:.3f} s for {d['spp']} spp, est. relMSE {d.get('relmse_estimate')}\")" "$f"
  done | tee "$logs/roulette.txt"
  ;;
esac
case $steps in *9*)
  # The bunny (the report's scene, shadow rays) and the bundled cloud at 1920x1080, 64 spp: this
  # build (8x4 pixel tiles), this build with OC_CUDA_PIXELS=rows, and the base build of step 7
  # where there is one, one after the other on the same card.
  for scene in bunny bunny-cloud; do
    run_step "$scene-1080p" 120 "$bin/octocloud" render --backend cuda --scene "assets/scenes/$scene.json" \
      --size 1920x1080 --spp 64 --out "$logs/$scene-1080p.png" --stats "$logs/$scene-1080p.json"
    OC_CUDA_PIXELS=rows run_step "$scene-1080p-rows" 120 "$bin/octocloud" render --backend cuda \
      --scene "assets/scenes/$scene.json" --size 1920x1080 --spp 64 --out "$logs/$scene-1080p-rows.png" \
      --stats "$logs/$scene-1080p-rows.json"
    [ -x "$bin/base/octocloud" ] && run_step "$scene-1080p-base" 120 "$bin/base/octocloud" render \
      --backend cuda --scene "assets/scenes/$scene.json" --size 1920x1080 --spp 64 \
      --out "$logs/$scene-1080p-base.png" --stats "$logs/$scene-1080p-base.json"
  done
  for f in "$logs"/*-1080p*.json; do
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"{sys.argv[1].rsplit('/',1)[-1]}: {d['samples_per_second']/1e6:.2f} M samples/s, {d['render_seconds']:.3f} s for {d['spp']} spp\")" "$f"
  done | tee "$logs/throughput.txt"
  ;;
esac
case $steps in *d*)
  design_render() {  # design_render NAME SCENE SPP ENV...
    local name=$1 scene=$2 spp=$3
    shift 3
    run_step "design-$name" 120 env "$@" "$bin/octocloud" render --backend cuda --scene "assets/scenes/$scene.json" \
      --size 1920x1080 --spp "$spp" --out "$logs/design-$name.png" --stats "$logs/design-$name.json"
  }
  for round in 1 2; do
    design_render "cloud-megakernel-$round" bunny-cloud 64 OC_CUDA_DESIGN=megakernel
    for regs in 64 80 96 128; do
      design_render "cloud-regen$regs-$round" bunny-cloud 64 OC_CUDA_DESIGN=regenerate OC_CUDA_REGEN_REGS=$regs
    done
  done
  design_render cloud-wavefront bunny-cloud 8 OC_CUDA_DESIGN=wavefront
  for round in 1 2; do
    design_render "bunny-megakernel-$round" bunny 64 OC_CUDA_DESIGN=megakernel
    design_render "bunny-regen64-$round" bunny 64 OC_CUDA_DESIGN=regenerate
  done
  for f in "$logs"/design-*.json; do
    python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"{sys.argv[1].rsplit('/',1)[-1]}: {d['samples_per_second']/1e6:.2f} M samples/s, {d['render_seconds']:.3f} s for {d['spp']} spp\")" "$f"
  done | tee "$logs/designs.txt"
  [ -x "$bin/oc_image_diff" ] && for r in regen64-1 regen128-1; do
    "$bin/oc_image_diff" "$logs/design-cloud-megakernel-1.png" "$logs/design-cloud-$r.png" 2>&1 | sed "s/^/$r: /"
  done | tee -a "$logs/designs.txt"
  ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -n 1)
  if [ -n "$ncu" ]; then
    for design in megakernel regenerate; do
      run_step "ncu-$design" 120 env OC_CUDA_DESIGN=$design "$ncu" --launch-skip 0 --launch-count 1 \
        --kernel-name-base demangled --kernel-name "regex:RenderPassKernel|regenerating_pass" --section LaunchStats --section Occupancy \
        --section SchedulerStats --section WarpStateStats \
        --metrics smsp__inst_executed.sum,smsp__thread_inst_executed.sum,smsp__thread_inst_executed_per_inst_executed.ratio \
        "$bin/octocloud" render --backend cuda --scene assets/scenes/bunny-cloud.json --size 640x360 --spp 1 \
        --out "$logs/ncu-$design.png"
    done
  fi
  ;;
esac
case $steps in *v*)
  if [ -f assets/smoke-0012.vdb ]; then
    for round in 1 2; do
      for interp in box linear; do
        run_step "smoke-$interp-$round" 120 "$bin/octocloud" render --backend cuda \
          --scene assets/scenes/smoke.json --interpolation "$interp" --size 1920x1080 --spp 64 \
          --out "$logs/smoke-$interp-$round.png" --stats "$logs/smoke-$interp-$round.json"
      done
    done
    for f in "$logs"/smoke-*.json; do
      python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"{sys.argv[1].rsplit('/',1)[-1]}: {d['samples_per_second']/1e6:.2f} M samples/s, {d['render_seconds']:.3f} s for {d['spp']} spp\")" "$f"
    done | tee "$logs/smoke-throughput.txt"
  else
    summary+=("SKIP  smoke (no assets/smoke-0012.vdb: scripts/make-smoke-vdb.sh)")
  fi
  ;;
esac
# What comes back: the device tool returns a handful of files of limited size, so every text log
# goes into one file (proof-logs.txt, each headed by its name) and the tarball holds the text
# files only (images stay there).
find "$logs" -type f \( -name '*.log' -o -name '*.txt' -o -name '*.json' -o -name '*.csv' \) | sort |
  while read -r f; do printf '\n##### %s\n' "${f#"$out"/}"; cat "$f"; done >"$out/proof-logs.txt"
(cd "$out" && find proof -type f \( -name '*.log' -o -name '*.txt' -o -name '*.json' -o -name '*.csv' \) -print0 |
  tar -czf proof.tar.gz --null -T -)
echo
echo "=== summary ($(head -n 1 "$logs/gpu.txt"))"
printf '%s\n' "${summary[@]}"
cat "$logs/check-summary.txt" 2>/dev/null
rm -rf "$logs"  # its text is in proof-logs.txt and proof.tar.gz
