#!/usr/bin/env bash
# Renders the reference scenes (bunny, bunny cloud, dragon, dragon cloud) with two octocloud
# binaries and compares the linear images byte for byte: the proof that a change which should
# keep every picture (a refactoring) does, or the size of the change (relMSE, with oc_image_diff)
# where it does not. Here on the CPU; on the GPU machine with BACKENDS="cpu cuda", which also
# compares the new build's CUDA images with its CPU images.
#   scripts/same-images.sh BEFORE_BIN AFTER_BIN [OUT_DIR]
# Each binary may sit beside a lib/ folder of its own (scripts/device/stage.sh); the images are
# small (160x160, a few spp) so that the CPU run takes about a minute.
set -uo pipefail
before=$1
after=$2
out=${3:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
assets=${OCTOCLOUD_ASSETS:-$root/assets}
mkdir -p "$out"
fails=0
# ", relMSE ... max_abs ..." of two images when oc_image_diff is at hand (IMAGE_DIFF, or beside
# the after binary), else nothing.
image_diff=${IMAGE_DIFF:-$(dirname "$after")/oc_image_diff}
measure() {
  [ -x "$image_diff" ] || return 0
  local result
  result=$(env LD_LIBRARY_PATH="$(dirname "$after")/lib:${LD_LIBRARY_PATH:-}" "$image_diff" "$1" "$2" 2>&1 | head -n 1)
  printf ' (%s)' "$result"
}
run() {  # run BIN NAME ARGS...: renders with the binary's own libraries
  local bin=$1 name=$2
  shift 2
  LD_LIBRARY_PATH="$(dirname "$bin")/lib:${LD_LIBRARY_PATH:-}" OCTOCLOUD_ASSETS="$assets" \
    "$bin" render "$@" --out "$out/$name.pfm" >"$out/$name.log" 2>&1
}
scenes=("bunny:--scene $assets/scenes/bunny.json --spp 4"
  "bunny-cloud:--scene $assets/scenes/bunny-cloud.json --spp 2 --res 0.02"
  "bunny-cache:--scene $assets/scenes/bunny.json --spp 4 --light-cache on"
  "bunny-glass:--scene $assets/scenes/bunny-glass.json --spp 4")
if [ -f "$assets/dragon_vrip.ply.gz" ]; then
  scenes+=("dragon:--scene $assets/scenes/dragon.json --spp 2"
    "dragon-cloud:--scene $assets/scenes/dragon-cloud.json --spp 1 --res 0.01")
else
  echo "(no assets/dragon_vrip.ply.gz: the dragon scenes are skipped; scripts/fetch-assets.sh)"
fi
for backend in ${BACKENDS:-cpu}; do
  for entry in "${scenes[@]}"; do
    name=${entry%%:*}
    read -r -a args <<<"${entry#*:}"
    args+=(--size 160x160 --backend "$backend")
    run "$before" "$name-$backend-before" "${args[@]}"
    rb=$?
    run "$after" "$name-$backend-after" "${args[@]}"
    ra=$?
    if [ $rb -ne 0 ] || [ $ra -ne 0 ]; then
      echo "FAIL  $name ($backend): exit $rb before, $ra after (logs in $out)"
      fails=$((fails + 1))
    elif cmp -s "$out/$name-$backend-before.pfm" "$out/$name-$backend-after.pfm"; then
      echo "SAME  $name ($backend): $(stat -c %s "$out/$name-$backend-after.pfm") bytes"
    else
      echo "DIFF  $name ($backend): the images differ$(measure "$out/$name-$backend-before.pfm" "$out/$name-$backend-after.pfm")"
      fails=$((fails + 1))
    fi
  done
done
# With both backends: the new build's CUDA image against its CPU image (the CPU is the
# reference; both round alike, so they should be the same bytes).
backends=" ${BACKENDS:-cpu} "
if [[ $backends == *" cpu "* && $backends == *" cuda "* ]]; then
  for entry in "${scenes[@]}"; do
    name=${entry%%:*}
    a="$out/$name-cpu-after.pfm" b="$out/$name-cuda-after.pfm"
    [ -f "$a" ] && [ -f "$b" ] || continue
    if cmp -s "$a" "$b"; then
      echo "SAME  $name: CUDA = CPU (after)"
    else
      echo "DIFF  $name: CUDA differs from CPU (after)$(measure "$a" "$b")"
      fails=$((fails + 1))
    fi
  done
fi
echo "$fails differences or failures"
[ "$fails" -eq 0 ]
