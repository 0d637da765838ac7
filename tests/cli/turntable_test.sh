#!/usr/bin/env bash
# `octocloud render --turntable N`: N frames written by the pattern, frame 0 equal to the still,
# frame 1 of 4 equal to a still from the camera turned a quarter about the up axis (to rounding:
# its eye's third coordinate is 1e-16, not 0), .mp4 through ffmpeg on PATH (a stand-in ffmpeg
# that checks what it is given; a clear error without one; the real one, checked with ffprobe,
# where it is installed), bad N and patterns refused.
#   turntable_test.sh OCTOCLOUD OC_IMAGE_DIFF ASSET_DIR [mp4]
# With mp4, only the encode through the real ffmpeg (ctest's cli.turntable_mp4): exit 77, which
# ctest reports as skipped, where ffmpeg or ffprobe is not installed (they are optional).
set -u
mode=${4:-all}
bin=$(realpath "$1")  # absolute: one case runs from another folder
diff_tool=$2
assets=$(realpath "$3")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
look=(--model "$assets/bunny.obj" --res 0.05 --size 40x30 --spp 2 --backend cpu --target 0,0,0)
base=("${look[@]}" --eye 0,0.3,2)
relmse() { "$diff_tool" "$1" "$2" | sed -n 's/^relmse \([^ ]*\) .*/\1/p'; }
lt() { python3 -c "import sys; sys.exit(0 if float('$1') < float('$2') else 1)"; }

# The real ffmpeg where it is installed: a playable .mp4 with every frame, odd sizes padded to
# even, under a name ffmpeg would otherwise read as a protocol (take:1), with a '%' in the
# folder and in TMPDIR (ffmpeg reads its input name printf-style).
real_mp4() {
  mkdir -p "$tmp/100%" "$tmp/tmp%d"
  probe() { ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,nb_read_frames,width,height -of csv=p=0 "$1"; }
  if (cd "$tmp/100%" && TMPDIR="$tmp/tmp%d" "$bin" render --model "$assets/bunny.obj" --res 0.05 --size 41x31 --spp 2 --backend cpu --turntable 8 --out take:1.mp4 >"$tmp/out" 2>"$tmp/err"); then ok; else bad "mp4 through the real ffmpeg: $(cat "$tmp/err")"; fi
  p=$(probe "$tmp/100%/take:1.mp4" 2>&1)
  echo "ffprobe of the 8-frame 41x31 turntable: $p"
  case "$p" in *,42,32,8 | *,42,32,8,*) ok ;; *) bad "ffprobe: expected 42x32 and 8 frames, got '$p'" ;; esac
  [ -z "$(ls -A "$tmp/tmp%d")" ] && ok || bad "the temporary frames were left: $(ls -A "$tmp/tmp%d")"
}

if [ "$mode" = mp4 ]; then
  if ! command -v ffmpeg >/dev/null || ! command -v ffprobe >/dev/null; then
    echo "SKIPPED: ffmpeg/ffprobe not installed (optional: apt-get install ffmpeg); the real encode is not tested"
    exit 77
  fi
  real_mp4
  echo "turntable mp4: $pass passed, $fail failed"
  [ $fail -eq 0 ]
  exit
fi

# Frames by the pattern (the folder is created), each path on stdout.
if "$bin" render "${base[@]}" --turntable 4 --out "$tmp/frames/%03d.pfm" >"$tmp/out" 2>"$tmp/err"; then ok; else bad "turntable render: $(cat "$tmp/err")"; fi
for k in 000 001 002 003; do
  if [ -s "$tmp/frames/$k.pfm" ] && grep -qx "$tmp/frames/$k.pfm" "$tmp/out"; then ok; else bad "frame $k not written or not printed"; fi
done
[ ! -e "$tmp/frames/004.pfm" ] && ok || bad "a fifth frame was written"
grep -q "4 of 4 turntable frames" "$tmp/err" && ok || bad "no turntable summary on stderr: $(cat "$tmp/err")"
# Frame 0 is the still, exactly.
"$bin" render "${base[@]}" --out "$tmp/still.pfm" >/dev/null 2>&1 || bad "still render"
r=$(relmse "$tmp/frames/000.pfm" "$tmp/still.pfm")
[ "$r" = "0" ] && ok || bad "frame 0 differs from the still (relmse $r)"
# Frame 1 of 4: the eye turned a quarter about +y (right-handed: +z goes to +x).
"$bin" render "${look[@]}" --eye 2,0.3,0 --out "$tmp/quarter.pfm" >/dev/null 2>&1 || bad "quarter still"
r1=$(relmse "$tmp/frames/001.pfm" "$tmp/quarter.pfm")
noise=$(relmse "$tmp/frames/001.pfm" "$tmp/frames/000.pfm")
echo "frame 1 against the quarter-turn still: relmse $r1; against frame 0: $noise"
lt "$r1" 1e-4 && ok || bad "frame 1 is not the quarter-turn view (relmse $r1)"
lt 1e-2 "$noise" && ok || bad "frames 0 and 1 look the same (relmse $noise)"

# PNG frames with an unpadded number.
if "$bin" render "${base[@]}" --turntable 2 --out "$tmp/t%d.png" >/dev/null 2>&1 && [ -s "$tmp/t0.png" ] && [ -s "$tmp/t1.png" ]; then ok; else bad "png frames t0.png t1.png"; fi

# .mp4: a clear error without ffmpeg on PATH, nothing written.
PATH=/nonexistent "$bin" render "${base[@]}" --turntable 2 --out "$tmp/turn.mp4" >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q "ffmpeg" "$tmp/err" && [ ! -e "$tmp/turn.mp4" ]; then ok; else bad "mp4 without ffmpeg: exit $rc, $(cat "$tmp/err")"; fi
# With an ffmpeg on PATH (a stand-in that checks its input frames and writes the output).
mkdir -p "$tmp/fakebin"
cat >"$tmp/fakebin/ffmpeg" <<'FAKE'
#!/usr/bin/env bash
# Paths come as file:PATH; -nostdin must be there (else ffmpeg reads the terminal).
in="" out="${@: -1}" nostdin=no
while [ $# -gt 0 ]; do [ "$1" = "-i" ] && in=$2; [ "$1" = "-nostdin" ] && nostdin=yes; shift; done
in=${in#file:} out=${out#file:}
[ $nostdin = yes ] || { echo "no -nostdin" >&2; exit 4; }
dir=$(dirname "$in")
n=$(ls "$dir"/*.png | wc -l)
[ -s "$dir/000000.png" ] || { echo "no first frame" >&2; exit 3; }
echo "$n frames from $in" > "$out"
FAKE
chmod +x "$tmp/fakebin/ffmpeg"
if PATH="$tmp/fakebin:$PATH" "$bin" render "${base[@]}" --turntable 3 --out "$tmp/turn.mp4" >"$tmp/out" 2>"$tmp/err" &&
  grep -q "^3 frames from .*%06d.png" "$tmp/turn.mp4" && grep -qx "$tmp/turn.mp4" "$tmp/out"; then ok; else bad "mp4 through ffmpeg: $(cat "$tmp/err") $(cat "$tmp/turn.mp4" 2>/dev/null)"; fi
# A failing ffmpeg (after writing part of its output) is reported; the video there stays.
printf '#!/bin/sh\nfor a; do out=$a; done; echo partial > "${out#file:}"; exit 5\n' >"$tmp/fakebin/ffmpeg"
PATH="$tmp/fakebin:$PATH" "$bin" render "${base[@]}" --turntable 2 --out "$tmp/turn.mp4" >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && grep -q "ffmpeg failed (exit status 5)" "$tmp/err" && ok || bad "failing ffmpeg: exit $rc, $(cat "$tmp/err")"
grep -q "^3 frames from" "$tmp/turn.mp4" && ok || bad "a failed encode replaced the earlier video: $(cat "$tmp/turn.mp4")"
[ -z "$(ls -A "$tmp" | grep partial)" ] && ok || bad "a failed encode left its partial file: $(ls -A "$tmp")"

# Bad input: one line, exit 1, nothing rendered.
expect_error() {  # what pattern args...
  local what=$1 pattern=$2
  shift 2
  timeout 60 "$bin" render "${base[@]}" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 1 ] && [ "$(grep -c . "$tmp/err")" -eq 1 ] && grep -qiE -- "$pattern" "$tmp/err"; then ok; else bad "$what: exit $rc, $(cat "$tmp/err")"; fi
}
expect_error "zero frames" "between 1 and" --turntable 0 --out "$tmp/a%d.png"
expect_error "negative frames" "between 1 and" --turntable -3 --out "$tmp/a%d.png"
expect_error "too many frames" "between 1 and" --turntable 1000000 --out "$tmp/a%d.png"
expect_error "no frame number" "frame number" --turntable 2 --out "$tmp/a.png"
expect_error "two frame numbers" "more than one" --turntable 2 --out "$tmp/a%d-%d.png"
expect_error "other directive" "frame number" --turntable 2 --out "$tmp/a%s.png"
expect_error "bad frame format" "unsupported" --turntable 2 --out "$tmp/a%04d.jpg"
expect_error "checkpoint" "checkpoint" --turntable 2 --checkpoint 1 --out "$tmp/a%d.png"
expect_error "number in a folder" "in the file name" --turntable 2 --out "$tmp/take%d/a.png"
expect_error "uncreatable folder" "cannot create" --turntable 2 --out "/proc/nope/%d.png"
[ ! -e "$tmp/a0.png" ] && [ ! -e "$tmp/take0" ] && ok || bad "a refused turntable wrote a frame"

echo "turntable: $pass passed, $fail failed"
[ $fail -eq 0 ]
