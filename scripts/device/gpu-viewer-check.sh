#!/usr/bin/env bash
# GPU machine only. The viewer there (no display, no GL dispatch libraries, no GLFW): unpacks
# the GL dispatch libraries into / and Xvfb, Mesa, GLFW and X client libraries into /opt/x (the
# Debian packages that scripts/device/fetch-viewer-packages.sh downloaded here into
# BIN_DIR/gl/ and BIN_DIR/gl/x/), starts Xvfb, and runs `octocloud view` with the NVIDIA and the
# Mesa GLX vendor library at 1280x720 and 1920x1080 with --frames, printing the viewer's own
# figures (display path, ms per frame) and saving screenshots to $OUT.
#   here:  scripts/device/stage.sh build && scripts/device/fetch-viewer-packages.sh
#   there: scripts/device/gpu-viewer-check.sh [BIN_DIR, default .device]
# The packages are about 58 MB: carry .device with only the octocloud binary staged to stay
# under the device tool's 64 MiB.
set -uo pipefail
bin=${1:-.device}
out=${OUT:-$PWD/gpu-out}
mkdir -p "$out"
# The packages come from GL_DIR (default BIN_DIR/gl). When the binaries and the packages do not
# fit one carry (64 MiB), two calls on the same warm machine: the first with GL_DIR set and
# UNPACK_ONLY=1 (the packages carried, unpacked, nothing run), the second right after with the
# binaries only (the unpacked /opt/x is still there).
gl=${GL_DIR:-$bin/gl}
if [ -d "$gl/x" ]; then
  for f in "$gl"/*.deb; do dpkg -x "$f" /; done
  ldconfig
  mkdir -p /opt/x
  for f in "$gl"/x/*.deb; do dpkg -x "$f" /opt/x; done
elif [ ! -x /opt/x/usr/bin/Xvfb ]; then
  echo "no $gl/x and nothing unpacked in /opt/x: run scripts/device/fetch-viewer-packages.sh here first" >&2
  exit 1
fi
if [ "${UNPACK_ONLY:-0}" = 1 ]; then
  echo "unpacked $gl into / and /opt/x"
  exit 0
fi
x=/opt/x/usr/lib/x86_64-linux-gnu
# Xvfb runs xkbcomp from its built-in path.
[ -e /usr/bin/xkbcomp ] || ln -s /opt/x/usr/bin/xkbcomp /usr/bin/xkbcomp
export LD_LIBRARY_PATH="$bin/lib:$x:/opt/x/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
export LIBGL_DRIVERS_PATH="$x/dri"
export OCTOCLOUD_ASSETS="$PWD/assets"
/opt/x/usr/bin/Xvfb :77 -screen 0 2048x1200x24 -nolisten tcp -xkbdir /opt/x/usr/share/X11/xkb >"$out/xvfb.log" 2>&1 &
xvfb=$!
sleep 2
export DISPLAY=:77
for vendor in nvidia mesa; do
  export __GLX_VENDOR_LIBRARY_NAME=$vendor
  for size in 1280x720 1920x1080; do
    echo "=== GLX vendor $vendor, $size"
    timeout 120 "$bin/octocloud" view --backend cuda --light-cache on --size "$size" --frames 240 \
      --screenshot "$out/view-$vendor-$size.png" 2>&1 | tail -n 15
    echo "exit $?"
  done
done
# The bundled physical cloud in the viewer at 1080p (issue 20: passes a second at 1 spp).
export __GLX_VENDOR_LIBRARY_NAME=nvidia
echo "=== GLX vendor nvidia, 1920x1080, the bundled cloud (physical)"
timeout 120 "$bin/octocloud" view --backend cuda --scene assets/scenes/bunny-cloud.json --size 1920x1080 \
  --frames 240 --screenshot "$out/view-cloud-1920x1080.png" 2>&1 | tail -n 15
echo "exit $?"
timeout 120 "$bin/octocloud" render --backend cuda --light-cache on --size 1280x720 --spp 240 --out "$out/render-1280x720.png" 2>&1 | tail -n 3
kill "$xvfb" 2>/dev/null
tail -n 5 "$out/xvfb.log"
