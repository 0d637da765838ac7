#!/usr/bin/env bash
# Bakes the bundled smoke example with Debian's blender (apt-get install blender): a 48-cell
# Mantaflow smoke, 12 frames, OpenVDB cache; copies frames 8 and 12 to assets/smoke-0008.vdb and
# assets/smoke-0012.vdb (ignored by git, like the dragon). Blender 3.4's background bake fails now
# and then (AttributeError ... getDataPointer): the bake is retried up to five times.
#   scripts/make-smoke-vdb.sh [RESOLUTION] [FRAMES]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
res=${1:-48}
frames=${2:-12}
command -v blender >/dev/null || { echo "make-smoke-vdb: needs blender (apt-get install blender)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for attempt in 1 2 3 4 5; do
  rm -rf "$work/cache"
  if blender -b --factory-startup --python "$root/scripts/make-smoke-vdb.py" -- "$work/cache" "$res" "$frames" \
      >"$work/log" 2>&1 && ls "$work"/cache/data/*.vdb >/dev/null 2>&1; then
    break
  fi
  echo "make-smoke-vdb: bake attempt $attempt failed (last lines below); retrying" >&2
  tail -3 "$work/log" >&2
  [ "$attempt" = 5 ] && { echo "make-smoke-vdb: the bake failed five times" >&2; exit 1; }
done
for f in 8 "$frames"; do
  src=$(printf "%s/cache/data/fluid_data_%04d.vdb" "$work" "$f")
  [ -f "$src" ] || { echo "make-smoke-vdb: $src was not written" >&2; ls "$work/cache/data" >&2; exit 1; }
  cp "$src" "$(printf "%s/assets/smoke-%04d.vdb" "$root" "$f")"
  echo "make-smoke-vdb: wrote $(printf "assets/smoke-%04d.vdb" "$f")"
done
