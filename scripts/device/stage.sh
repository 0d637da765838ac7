#!/usr/bin/env bash
# Run HERE. Stages what the GPU machine needs from a CUDA build folder (default build/, the
# release preset's) into .device/ (git-ignored): the binaries and the shared libraries that
# machine lacks (TBB, GLFW and X11). Then carry .device (and
# assets/dragon_vrip.ply.gz for the dragon figures) with the device tool and run
# scripts/device/gpu-check.sh there.
#   scripts/device/stage.sh [BUILD_DIR [DEST [BASE_OCTOCLOUD]]]   (DEST defaults to .device;
#   another folder for a second build, e.g. a baseline timed in the same run, must be git-ignored
#   too). BASE_OCTOCLOUD: an older build's binary, compressed into DEST/base/octocloud.xz for
#   scripts/same-images.sh there (gpu-proof.sh step 7).
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/../.." && pwd)
dest=${2:-$root/.device}
rm -rf "$dest"
mkdir -p "$dest/lib"
bins=(octocloud tests/oc_gpu_tests tests/oc_image_diff bench/oc_figures bench/oc_trav_bench
  bench/oc_gpu_build_bench bench/oc_light_cache_bench bench/oc_scaling bench/oc_res_change_bench)
for b in "${bins[@]}"; do
  [ -x "$build/$b" ] && cp "$build/$b" "$dest/"
done
# GNU parallel (a Perl script) for the split renders' test there, which has none.
mkdir -p "$dest/bin"
[ -x /usr/bin/parallel ] && cp /usr/bin/parallel "$dest/bin/"
# Every shared library the binaries load except the C and C++ runtimes (newer there).
for b in "$dest"/oc*; do
  [ -x "$b" ] || continue
  ldd "$b" | awk '$3 ~ /^\// {print $3}' | while read -r path; do
    case $(basename "$path") in
      libc.so*|libm.so*|libstdc++.so*|libgcc_s.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*) ;;
      *) cp -Ln "$path" "$dest/lib/" ;;
    esac
  done
done
if [ -n "${3:-}" ]; then
  mkdir -p "$dest/base"
  xz -9 -c "$3" >"$dest/base/octocloud.xz"
fi
ls -la "$dest" "$dest/lib"
