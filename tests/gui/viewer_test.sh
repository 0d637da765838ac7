#!/usr/bin/env bash
# GUI test of `octocloud view` under Xvfb (Mesa llvmpipe), CPU backend, bundled bunny, 480x360.
#   viewer_test.sh frames|interactive|wait|errors OCTOCLOUD [PYTHON]
# frames:      --frames N --screenshot: right size, shows the cloud (varied, unlike a view with the
#              model out of sight), equal to `octocloud render` at the same settings, panel option.
# interactive: xdotool as a person: P screenshots into --screenshot-dir, a left drag changes the
#              view, W draws the octree boxes (on the model only) and W again restores the image
#              exactly, wheel and right drag move the camera, R gives the start image back exactly,
#              F frames, Space pauses and resumes, a resize (down to 1x1 and back) keeps rendering
#              at the new size, Esc quits with status 0.
# wait:        while a long light cache is being made (the exact cache, 4096 samples a leaf), the
#              image shows (lit by shadow rays, marked in the screenshot name), an orbit changes
#              it within a second, and Esc quits at once (the build is cancelled).
# errors:      no DISPLAY, unwritable screenshot, missing model, over-budget resolution: one clear
#              message and exit status 1, never a crash.
set -u
part=$1
bin=$2
py=${3:-python3}
here=$(cd "$(dirname "$0")" && pwd)
png="$py $here/png_tool.py"
work=$(mktemp -d /tmp/oc-gui-test.XXXXXX)
# OC_GUI_KEEP=1 keeps the images for a look.
trap 'if [ -n "${OC_GUI_KEEP:-}" ]; then echo "images kept in $work"; else rm -rf "$work"; fi' EXIT
cd "$work" || exit 1
xvfb() { xvfb-run -a -s "-screen 0 1280x800x24" "$@"; }
# The fixed start state of every run: CPU, small, 2 samples per pixel.
common=(--backend cpu --size 480x360 --spp 2)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
check() { "$@" || fail "$*"; }

frames_part() {
  xvfb "$bin" view "${common[@]}" --frames 4 --screenshot "$work/view.png" > out.txt 2> err.txt
  local rc=$?
  cat err.txt
  [ $rc -eq 0 ] || fail "view --frames exited with $rc"
  grep -qx "$work/view.png" out.txt || fail "the screenshot path is not printed on stdout"
  check $png size view.png 480 360
  check $png varied view.png
  # The model far out of view (looking away from it): sky and ground only.
  xvfb "$bin" view "${common[@]}" --frames 4 --eye 0,0.25,2.3 --target 0,0.25,12 --screenshot "$work/away.png" \
    > /dev/null 2>&1 || fail "view (looking away) failed"
  check $png differ view.png away.png 0.10
  # Same kernels, seed and camera: the viewer's image is the headless renderer's image.
  "$bin" render "${common[@]}" --out "$work/render.png" > /dev/null 2>&1 || fail "render failed"
  check $png same view.png render.png 1
  # The physical medium in the viewer: the same image as the headless renderer's, and not the
  # report model's.
  local phys=(--medium physical --sigma-t 12 --albedo 0.9,0.9,0.9 --g 0.6 --max-volume-bounces 32)
  xvfb "$bin" view "${common[@]}" "${phys[@]}" --frames 4 --screenshot "$work/view-phys.png" \
    > /dev/null 2>&1 || fail "view --medium physical failed"
  "$bin" render "${common[@]}" "${phys[@]}" --out "$work/render-phys.png" > /dev/null 2>&1 ||
    fail "render --medium physical failed"
  check $png same view-phys.png render-phys.png 1
  check $png differ view.png view-phys.png 0.10
  # A frame shows its own pass: one frame after the model appears (its first pass, 1 spp), the
  # second frame's pass is on screen (2 spp, the headless image), not one pass behind.
  xvfb "$bin" view "${common[@]}" --frames 1 --screenshot "$work/one.png" > /dev/null 2>&1 ||
    fail "view --frames 1 failed"
  check $png same one.png render.png 1
  # With the panel: same size, the panel covers part of it.
  xvfb "$bin" view "${common[@]}" --frames 4 --screenshot "$work/panel.png" --screenshot-panel \
    > /dev/null 2>&1 || fail "view --screenshot-panel failed"
  check $png size panel.png 480 360
  check $png differ view.png panel.png 0.10
  # High-DPI: at Xft.dpi 192 (content scale 2) the panel is drawn twice as large.
  xvfb-run -a -s "-screen 0 1280x800x24 -noreset" bash -c "$py '$here/x_set_dpi.py' 192 &&
    '$bin' view ${common[*]} --frames 4 --screenshot '$work/panel2x.png' --screenshot-panel" \
    > /dev/null 2>&1 || fail "view at 192 dpi failed"
  check $png size panel2x.png 480 360
  local f1 f2
  f1=$($png differ view.png panel.png 0 | sed -n 's/.*diff [0-9]*, \([0-9.]*\)% pixels.*/\1/p')
  f2=$($png differ view.png panel2x.png 0 | sed -n 's/.*diff [0-9]*, \([0-9.]*\)% pixels.*/\1/p')
  echo "panel covers ${f1}% at 96 dpi, ${f2}% at 192 dpi"
  $py -c "import sys; sys.exit(0 if float('$f2') > 1.3 * float('$f1') else 1)" ||
    fail "the panel did not scale with the content scale"
  [ ! -e imgui.ini ] || fail "imgui.ini was written into the working folder"
}

# ---- interactive: runs inside one Xvfb --------------------------------------------------------
interactive_inner() {
  local shots="$work/shots"
  mkdir -p "$shots"
  "$bin" view "${common[@]}" --screenshot-dir "$shots" > out.txt 2> err.txt &
  local pid=$!
  local wid
  wid=$(timeout 30 xdotool search --sync --onlyvisible --name '^octocloud' | head -1)
  if [ -z "$wid" ]; then
    fail "no viewer window"
    kill "$pid"
    return
  fi
  xdotool windowfocus --sync "$wid"
  xdotool mousemove --window "$wid" 420 200  # over the image, right of the panel
  local n=0
  # Presses P and waits for the new screenshot; repeats until it has the target spp (the image
  # is done). Leaves the file as $shots/../$1.png.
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
      if [ -z "$f" ]; then fail "P wrote no octocloud-*.png into --screenshot-dir"; return; fi
      # A finished image with the light cache (not "-2spp-shadow-rays.png", the provisional image
      # while the cache is being made).
      if [[ "$f" == *-2spp.png || "$f" == *-2spp-[0-9]*.png ]]; then cp "$f" "$work/$name.png"; return; fi
      sleep 0.3
    done
    fail "no finished image for $name"
  }
  shot start
  check $png size start.png 480 360
  # Left drag over the image: orbit.
  xdotool mousemove --window "$wid" 380 200 mousedown 1
  for i in $(seq 1 10); do xdotool mousemove --window "$wid" $((380 + 8 * i)) $((200 + 2 * i)); sleep 0.03; done
  xdotool mouseup 1
  sleep 0.5
  shot dragged
  check $png differ start.png dragged.png 0.05
  # W: the octree's boxes over the model.
  xdotool key w
  shot boxes
  check $png overlay dragged.png boxes.png
  xdotool key w
  shot no_boxes
  check $png same dragged.png no_boxes.png 0  # toggling the overlay did not reset or alter the image
  # Wheel (dolly) and right drag (pan) change the view.
  xdotool click 4 click 4 click 4
  sleep 0.5
  shot wheeled
  check $png differ dragged.png wheeled.png 0.05
  xdotool mousemove --window "$wid" 440 150 mousedown 3
  for i in $(seq 1 8); do xdotool mousemove --window "$wid" $((440 - 3 * i)) $((150 + 4 * i)); sleep 0.03; done
  xdotool mouseup 3
  sleep 0.5
  shot panned
  check $png differ wheeled.png panned.png 0.05
  # R: back to the start camera; same camera, seed and spp give the start image exactly.
  xdotool key r
  sleep 0.5
  shot reset
  check $png same start.png reset.png 0
  # F frames the model (the start view is not framed).
  xdotool key f
  sleep 0.5
  shot framed
  check $png differ start.png framed.png 0.05
  # Space pauses: a camera change then renders nothing (the last image stays) until Space again.
  xdotool key space
  xdotool key r
  sleep 1
  shot paused
  check $png same framed.png paused.png 0
  xdotool key space
  sleep 0.5
  shot resumed
  check $png same start.png resumed.png 0
  # Resize, down to a single pixel and back: rendering goes on at the new framebuffer size.
  xdotool windowsize "$wid" 1 1
  sleep 1
  kill -0 "$pid" 2>/dev/null || fail "the viewer died at a 1x1 window"
  xdotool windowsize "$wid" 400 300
  sleep 1
  shot resized
  check $png size resized.png 400 300
  check $png varied resized.png
  ls "$shots"/octocloud-*-2spp*.png > /dev/null || fail "no octocloud-*.png in --screenshot-dir"
  grep -q "^$shots/octocloud-.*spp.*\.png$" out.txt || fail "screenshot paths are not printed on stdout"
  xdotool key Escape
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    fail "Esc did not quit"
    kill "$pid"
  fi
  wait "$pid"
  local rc=$?
  [ $rc -eq 0 ] || fail "viewer exited with $rc after Esc"
  cat err.txt
  echo "screenshots: $(ls "$shots" | wc -l)"
}

# ---- wait: an orbit while a long light cache is being made shows within a second --------------
# The exact cache with 4096 samples a leaf (tens of seconds on 2 cores) stands for any long
# build: the viewer renders with shadow rays meanwhile, so the camera follows at once.
wait_inner() {
  local shots="$work/shots"
  mkdir -p "$shots"
  # One sample per pixel: the images compared have the same spp and seed, so only the camera
  # can make them differ.
  "$bin" view --backend cpu --size 480x360 --spp 1 --light-cache-samples 4096 \
    --screenshot-dir "$shots" > out.txt 2> err.txt &
  local pid=$!
  local wid
  wid=$(timeout 30 xdotool search --sync --onlyvisible --name '^octocloud' | head -1)
  if [ -z "$wid" ]; then
    fail "no viewer window"
    kill "$pid"
    return
  fi
  xdotool windowfocus --sync "$wid"
  xdotool mousemove --window "$wid" 420 200
  local n=0
  # Presses P and waits (at most 2 s) for the screenshot; prints its path.
  grab() {
    n=$((n + 1))
    xdotool key p
    local f
    for _ in $(seq 1 200); do
      f=$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)
      [ "$f" -ge "$n" ] && break
      sleep 0.01
    done
    ls -t "$shots"/octocloud-*.png 2>/dev/null | head -1
  }
  # Wait for a first image of the model (any spp, lit by shadow rays while the cache is made).
  local first=""
  for _ in $(seq 1 60); do
    first=$(grab)
    [[ "$first" == *-1spp* ]] && $png varied "$first" > /dev/null 2>&1 && break
    sleep 0.2
  done
  [ -n "$first" ] || { fail "no screenshot"; kill "$pid"; return; }
  cp "$first" before.png
  [[ "$first" == *-shadow-rays*.png ]] || fail "the first image is not marked as lit by shadow rays ($first): was the cache not being made?"
  # Orbit: a left drag over the image.
  xdotool mousemove --window "$wid" 380 200 mousedown 1
  for i in $(seq 1 10); do xdotool mousemove --window "$wid" $((380 + 8 * i)) $((200 + 2 * i)); sleep 0.02; done
  xdotool mouseup 1
  local t0 t1 f changed=""
  t0=$(date +%s.%N)
  while :; do
    f=$(grab)
    t1=$(date +%s.%N)
    if [[ "$f" == *-1spp-shadow-rays*.png ]] && $png differ before.png "$f" 0.05 > /dev/null 2>&1; then
      changed=$f
      break
    fi
    $py -c "import sys; sys.exit(0 if $t1 - $t0 < 1.0 else 1)" || break
  done
  local dt
  dt=$($py -c "print(f'{$t1 - $t0:.3f}')")
  if [ -n "$changed" ]; then
    echo "the orbit showed after ${dt} s ($changed)"
    $py -c "import sys; sys.exit(0 if $t1 - $t0 < 1.0 else 1)" || fail "the orbit took ${dt} s to show"
    [[ "$changed" == *-shadow-rays*.png ]] || fail "the cache was done before the orbit showed: the test did not test a wait"
  else
    fail "the orbit did not change the image within 1 s (${dt} s)"
  fi
  xdotool key Escape
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    fail "Esc did not quit while the light cache was being made"
    kill "$pid"
  fi
  wait "$pid"
  local rc=$?
  [ $rc -eq 0 ] || fail "viewer exited with $rc after Esc"
  cat err.txt
}

errors_part() {
  # No display: one line pointing to `octocloud render`, status 1.
  env -u DISPLAY -u WAYLAND_DISPLAY "$bin" view "${common[@]}" > out.txt 2> err.txt
  local rc=$?
  cat err.txt
  [ $rc -eq 1 ] || fail "no DISPLAY: exit status $rc, expected 1"
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "no DISPLAY: expected one line on stderr"
  grep -q "octocloud render" err.txt || fail "no DISPLAY: the message does not point to octocloud render"
  # Unwritable screenshot: a message and status 1, no crash.
  xvfb "$bin" view "${common[@]}" --frames 3 --screenshot /nonexistent-folder/x.png > out.txt 2> err.txt
  rc=$?
  cat err.txt
  [ $rc -eq 1 ] || fail "unwritable --screenshot: exit status $rc, expected 1"
  grep -q "/nonexistent-folder/x.png" err.txt || fail "unwritable --screenshot: no message naming the path"
  # Missing model: the window stays up, the message names the file; --frames then exits with 1.
  xvfb "$bin" view "${common[@]}" --frames 3 --model /nonexistent/model.obj > out.txt 2> err.txt
  rc=$?
  cat err.txt
  [ $rc -eq 1 ] || fail "missing model: exit status $rc, expected 1"
  grep -q "/nonexistent/model.obj" err.txt || fail "missing model: no message naming the file"
  # A start resolution over the memory budget: refused with the estimate, no crash.
  xvfb "$bin" view "${common[@]}" --frames 3 --res 0.0005 --max-octree-mb 4 > out.txt 2> err.txt
  rc=$?
  cat err.txt
  [ $rc -eq 1 ] || fail "over budget: exit status $rc, expected 1"
  grep -q "budget" err.txt || fail "over budget: no message about the budget"
}

case $part in
  frames) frames_part ;;
  interactive)
    # Re-enter this script inside one Xvfb so that xdotool talks to the viewer's display.
    xvfb bash "$here/$(basename "$0")" interactive-inner "$bin" "$py"
    exit $? ;;
  interactive-inner) interactive_inner ;;
  wait)
    xvfb bash "$here/$(basename "$0")" wait-inner "$bin" "$py"
    exit $? ;;
  wait-inner) wait_inner ;;
  errors) errors_part ;;
  *) echo "usage: $0 frames|interactive|wait|errors OCTOCLOUD [PYTHON]"; exit 2 ;;
esac
if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed ($part)"
