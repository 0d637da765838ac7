#!/usr/bin/env bash
# GPU machine only. Issue 9's cloud benchmark (oc_figures --physical: the solid bunny, r = 0.01,
# coverage density, 1024x1024; time to relMSE 1e-2 and 1e-3, samples/s, scattering events a path,
# the viewer's 1920x1080 rate), with its reference of 2 x 8192 = 16,384 spp rendered in two calls,
# since one device call may run 10 minutes at most (a part takes about 250 s on an H200):
#   there, call 1:  scripts/device/gpu-physical.sh .device 1
#                   -> $OUT/cloud-ref-1.pfm (8192 spp, seed 1); bring it back and carry it as
#                      .device-ref/cloud-ref-1.pfm (git-ignored) in call 2
#   there, call 2:  scripts/device/gpu-physical.sh .device 2 .device-ref/cloud-ref-1.pfm
#                   -> seed 2's 8192 spp averaged with part 1, then the benchmark
# Logs to $OUT/physical-part{1,2}.log, JSON to $OUT/part{1,2}/figures.json.
set -uo pipefail
bin=${1:-.device}
part=${2:-1}
earlier=${3:-}
spp=${PART_SPP:-8192}
out=${OUT:-$PWD/gpu-out}
mkdir -p "$out/part$part"
export LD_LIBRARY_PATH="$bin/lib:${LD_LIBRARY_PATH:-}"
export OCTOCLOUD_ASSETS="$PWD/assets"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
args=(--backend cuda --physical --phys-ref-spp "$spp" --phys-ref-seed "$part" --out-dir "$out/part$part")
if [ "$part" = 1 ]; then
  args+=(--phys-ref-only)
else
  [ -f "$earlier" ] || { echo "gpu-physical: part $part needs part 1's PFM (got '$earlier')" >&2; exit 2; }
  args+=(--phys-ref-add "$earlier:$spp")
fi
"$bin/oc_figures" "${args[@]}" 2>&1 | tee "$out/physical-part$part.log"
status=${PIPESTATUS[0]}
[ -f "$out/part$part/cloud-ref-$part.pfm" ] && cp "$out/part$part/cloud-ref-$part.pfm" "$out/"
exit "$status"
