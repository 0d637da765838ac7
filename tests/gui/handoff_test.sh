#!/usr/bin/env bash
# GUI test of the viewer's hand-off to batch renders under Xvfb (Mesa llvmpipe), CPU backend,
# bundled bunny, 480x360, driven by xdotool as a person would:
#   handoff_test.sh OCTOCLOUD OC_IMAGE_DIFF [PYTHON]
# - a missing --screenshot-dir is created at start (said on stderr); one that cannot be is
#   refused at start with exit status 1;
# - P writes the PNG and, beside it, the accumulated image as .pfm and .exr (the EXR reads back
#   equal to the PFM; no .exr where the build has no OpenEXR);
# - after an orbit, Ctrl+S writes a scene file; `octocloud render --scene` of it at the same spp
#   and seed gives the viewer's PFM (relMSE far under the noise, which another seed shows);
# - Ctrl+C prints the equivalent command (also put on the clipboard), which runs and writes;
# - Ctrl+1 saves the view, R moves away, 1 brings the same image back; T turns the turntable;
# - a bad --model prints on stderr and shows in red over the image (outside the panel).
set -u
bin=$1
diff_tool=$2
py=${3:-python3}
here=$(cd "$(dirname "$0")" && pwd)
png="$py $here/png_tool.py"
if [ "${4:-}" != inner ]; then
  exec xvfb-run -a -s "-screen 0 1280x800x24" bash "$0" "$bin" "$diff_tool" "$py" inner
fi
work=$(mktemp -d /tmp/oc-gui-handoff.XXXXXX)
trap 'if [ -n "${OC_GUI_KEEP:-}" ]; then echo "images kept in $work"; else rm -rf "$work"; fi' EXIT
cd "$work" || exit 1
export XDG_STATE_HOME="$work/state"  # the recent-models file goes here, not into ~
common=(--backend cpu --size 480x360 --spp 2)
# P writes an .exr beside the PNG only where the build has OpenEXR (--version says which).
exr=no
"$bin" --version | grep -q "openexr: yes" && exr=yes
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
check() { "$@" || fail "$*"; }
relmse() { "$diff_tool" "$1" "$2" | sed -n 's/^relmse \([^ ]*\) .*/\1/p'; }
lt() { $py -c "import sys; sys.exit(0 if float('$1') < float('$2') else 1)"; }

# ---- folders at start -----------------------------------------------------------------------
"$bin" view "${common[@]}" --frames 2 --screenshot-dir /proc/no-such/shots > out.txt 2> err.txt
rc=$?
cat err.txt
[ $rc -eq 1 ] || fail "uncreatable --screenshot-dir: exit status $rc, expected 1"
grep -q "screenshot-dir /proc/no-such/shots" err.txt || fail "uncreatable --screenshot-dir: no message naming it"

# ---- bad model: stderr and red over the image -----------------------------------------------
"$bin" view "${common[@]}" --frames 3 --model /nonexistent/model.obj --screenshot "$work/bad.png" \
  --screenshot-panel > out.txt 2> err.txt
rc=$?
cat err.txt
[ $rc -eq 1 ] || fail "bad model: exit status $rc, expected 1"
grep -q "/nonexistent/model.obj" err.txt || fail "bad model: stderr does not name the file"
"$bin" view "${common[@]}" --frames 3 --screenshot "$work/good.png" --screenshot-panel > /dev/null 2>&1 ||
  fail "good model with the panel"
# The toast in the docked panel's footer (the panel ends before 40% of the width at this size;
# its sections scroll above the footer), nothing red over the image or the status strip.
check $png redtext bad.png 0.0 0.8 0.38 1.0 30
check $png redtext bad.png 0.40 0.0 1.0 1.0 0 0
# No model, yet the image shows the sky (and the ground), not the window's dark clear colour.
check $png bright bad.png 0.45 0.12 0.95 0.25 120
check $png redtext good.png 0.40 0.0 1.0 1.0 0 5

# ---- interactive ----------------------------------------------------------------------------
shots="$work/new/shots"  # missing: created at start
"$bin" view "${common[@]}" --screenshot-dir "$shots" > out.txt 2> err.txt &
pid=$!
wid=$(timeout 30 xdotool search --sync --onlyvisible --name '^octocloud' | head -1)
if [ -z "$wid" ]; then
  fail "no viewer window"
  kill "$pid"
  exit 1
fi
grep -q "created the screenshot folder $shots" err.txt || fail "the created folder is not said on stderr"
[ -d "$shots" ] || fail "--screenshot-dir was not created"
xdotool windowfocus --sync "$wid"
xdotool mousemove --window "$wid" 420 200  # over the image, right of the panel
n=0
# P until the screenshot has the target spp with the final light cache (a name without the
# cache's note: while a refined cache level is still to land, the film may be reset between the
# PNG and its linear copy); leaves $work/$1.{png,pfm,exr}.
shot() {
  local name=$1 f tries
  for tries in $(seq 1 40); do
    n=$((n + 1))
    xdotool key p
    for _ in $(seq 1 100); do
      f=$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)
      [ "$f" -ge "$n" ] && break
      sleep 0.1
    done
    f=$(ls -t "$shots"/octocloud-*.png 2>/dev/null | head -1)
    if [ -z "$f" ]; then fail "P wrote no png"; return; fi
    if [[ "$f" == *-2spp.png ]]; then
      # The .pfm and .exr follow the .png (within a few seconds on a loaded 2-core machine).
      for _ in $(seq 1 50); do
        [ -s "${f%.png}.pfm" ] && { [ $exr = no ] || [ -s "${f%.png}.exr" ]; } && break
        sleep 0.1
      done
      sleep 0.1
      cp "$f" "$work/$name.png"
      cp "${f%.png}.pfm" "$work/$name.pfm" || fail "no .pfm beside $f"
      if [ $exr = yes ]; then
        cp "${f%.png}.exr" "$work/$name.exr" || fail "no .exr beside $f"
      elif [ -e "${f%.png}.exr" ]; then
        fail "an .exr beside $f from a build without OpenEXR"
      fi
      return
    fi
    sleep 0.3
  done
  fail "no finished image for $name"
}
# Waits (up to 5 s) for a saved scene file other than $1 and prints the newest ("" if none).
new_scene() {
  local f=""
  for _ in $(seq 1 50); do
    f=$(ls -t "$shots"/octocloud-*.json 2>/dev/null | head -1)
    [ -n "$f" ] && [ "$f" != "$1" ] && break
    sleep 0.1
  done
  echo "$f"
}
shot start
check $png size start.png 480 360
grep -q "^$shots/octocloud-.*spp.*\.pfm$" out.txt || fail "the .pfm path is not printed on stdout"
if [ $exr = yes ]; then
  r=$(relmse start.exr start.pfm)
  [ "$r" = "0" ] || fail "the viewer's EXR does not read back equal to its PFM (relmse $r)"
  grep -q "^$shots/octocloud-.*spp.*\.exr$" out.txt || fail "the .exr path is not printed on stdout"
fi
# Orbit away from the start view, then save the scene.
xdotool mousemove --window "$wid" 380 200 mousedown 1
for i in $(seq 1 10); do xdotool mousemove --window "$wid" $((380 + 8 * i)) $((200 + 3 * i)); sleep 0.03; done
xdotool mouseup 1
sleep 0.5
shot orbited
check $png differ start.png orbited.png 0.05
xdotool key ctrl+s
scene=$(new_scene "")
if [ -z "$scene" ]; then
  fail "Ctrl+S wrote no scene file"
else
  grep -qx "$scene" out.txt || fail "the scene path is not printed on stdout"
  cat "$scene"
  "$bin" render --scene "$scene" --backend cpu --out "$work/batch.pfm" > /dev/null 2> batch-err.txt ||
    fail "render --scene of the saved scene: $(cat batch-err.txt)"
  "$bin" render --scene "$scene" --backend cpu --seed 4242 --out "$work/other-seed.pfm" > /dev/null 2>&1 ||
    fail "render --scene --seed 4242"
  same=$(relmse orbited.pfm batch.pfm)
  noise=$(relmse orbited.pfm other-seed.pfm)
  echo "viewer PFM against render --scene: relmse $same; against another seed: $noise"
  lt "$same" "$($py -c "print(0.01 * float('$noise'))")" ||
    fail "render --scene does not reproduce the viewer's image (relmse $same, noise $noise)"
  lt 1e-3 "$noise" || fail "another seed gives the same image: the comparison cannot fail"
fi
# Ctrl + left drag: the light follows the mouse around the target, its distance to the target
# kept; the image changes and the next saved scene has the new position.
xdotool keydown ctrl
xdotool mousemove --window "$wid" 380 200 mousedown 1
for i in $(seq 1 10); do xdotool mousemove --window "$wid" $((380 + 6 * i)) $((200 - 2 * i)); sleep 0.03; done
xdotool mouseup 1
xdotool keyup ctrl
sleep 0.5
shot lit
check $png differ orbited.png lit.png 0.02
xdotool key ctrl+s
lit_scene=$(new_scene "$scene")
if [ -z "$scene" ] || [ -z "$lit_scene" ] || [ "$lit_scene" = "$scene" ]; then
  fail "Ctrl+S after the light drag wrote no new scene file"
else
  $py - "$scene" "$lit_scene" <<'PY' || fail "the light drag: $(cat "$lit_scene")"
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
la, lb, t = a["light"]["position"], b["light"]["position"], b["camera"]["target"]
ra, rb = math.dist(la, t), math.dist(lb, t)
print(f"light {la} -> {lb}; distance to the target {ra:.6f} -> {rb:.6f}")
sys.exit(0 if math.dist(la, lb) > 0.1 and abs(ra - rb) < 1e-4 * ra else 1)
PY
fi
# Ctrl+Z takes the light's drag back (one undo step): the orbited image again.
xdotool key ctrl+z
sleep 0.5
grep -q "octocloud: undo" out.txt || fail "Ctrl+Z after the light drag: no undo"
shot unlit
check $png same orbited.png unlit.png 0
# Ctrl+C: the command on stdout (and the clipboard); it runs as printed.
xdotool key ctrl+c
cmd=""
for _ in $(seq 1 50); do
  cmd=$(grep " render --scene '" out.txt | tail -1)
  [ -n "$cmd" ] && break
  sleep 0.1
done
if [ -z "$cmd" ]; then
  fail "Ctrl+C printed no command"
else
  echo "copied: $cmd"
  eval "$cmd --backend cpu" > /dev/null 2>&1 || fail "the copied command failed: $cmd"
  out_png=$(echo "$cmd" | sed -n "s/.* --out '\(.*\)'$/\1/p")
  check $png size "$out_png" 480 360
fi
# Bookmarks: Ctrl+1 keeps the orbited view, R goes back to the start, 1 recalls it exactly.
xdotool key ctrl+1
xdotool key r
sleep 0.5
shot reset
check $png same start.png reset.png 0
xdotool key 1
sleep 0.5
shot recalled
check $png same orbited.png recalled.png 0
# The turntable: T turns the camera until T again.
xdotool key t
sleep 1.5
xdotool key t
sleep 0.5
shot turned
check $png differ recalled.png turned.png 0.05
xdotool key Escape
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$pid" 2>/dev/null; then
  fail "Esc did not quit"
  kill "$pid"
fi
wait "$pid"
rc=$?
[ $rc -eq 0 ] || fail "viewer exited with $rc after Esc"
cat err.txt
[ -s "$XDG_STATE_HOME/octocloud/recent-models" ] || fail "no recent-models file under XDG_STATE_HOME"

if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed (handoff)"
