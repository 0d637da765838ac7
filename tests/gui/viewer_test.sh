#!/usr/bin/env bash
# GUI test of `octocloud view` under Xvfb (Mesa llvmpipe), CPU backend, bundled bunny, 480x360.
#   viewer_test.sh frames|interactive|layout|taps|fixmodel|confirm|undo|wait|turntable|escape|interrupt|change|errors OCTOCLOUD [PYTHON]
# frames:      --frames N --screenshot: right size, shows the cloud (varied, unlike a view with the
#              model out of sight), equal to `octocloud render` at the same settings; with the panel
#              the window is the image plus the docked panel and status line, the image uncovered;
#              the panel scales with the DPI; the count AOV through the viridis colour map follows
#              the CLI's values.
# interactive: xdotool as a person: P screenshots into --screenshot-dir, a left drag changes the
#              view, W draws the octree boxes (on the model only) and W again restores the image
#              exactly, wheel and right drag move the camera, R gives the start image back exactly,
#              F frames, Space pauses and resumes, a resize (down to 1x1 and back) keeps rendering
#              at the new size, Esc quits with status 0.
# layout:      the panel docked beside the image at 640x480, 1280x720, 320x240 and regrown: the image
#              uncovered, the whole model in it (count AOV), the legend in the status line; Tab
#              hides all UI, the collapse button changes the image's width and back.
# taps:        frames slowed to 400 ms (OC_VIEWER_SLOW_FRAME_MS): a key tapped (pressed and
#              released) within one frame still takes effect (W, V, P).
# fixmodel:    a bad --model opens the File section with its path in the field and the keyboard
#              in it; with frames slowed to 300 ms, Ctrl+A, a typed path and Enter, each tapped
#              within one frame, open the bundled bunny (the text field loses no key).
# confirm:     a click at the resolution slider's left end (the finest the budget allows, about
#              a 100 M leaf build for the bunny) builds nothing: a question with the estimate
#              waits (printed on stdout too), Esc answers Cancel, the shown octree and image stay,
#              and a second Esc quits.
# wait:        while a long light cache is being made (4096 samples a leaf: tens of seconds on
#              2 cores), the image shows at once (lit by shadow rays, then by the cache's coarser
#              levels, marked in the screenshot names), an orbit changes it within a second (at the
#              same cache level), and Esc quits at once (the build cancelled).
# turntable:   T spins the view on the CPU backend: within half a second the image differs from
#              the still one, and half a second later again (each finished pass is shown).
# escape:      Esc with a combo box open closes it and the viewer stays; Esc again quits (0).
# undo:        a resolution change by the slider, Ctrl+Z: the image before it again (byte for
#              byte), Ctrl+Shift+Z: the changed one again.
# interrupt:   the physical cloud at 1280x720 on the CPU (passes of seconds): Esc during a pass
#              quits within 0.6 s (the pass stops at its next chunk of pixels; 1.1 s before), and
#              saves the view as a recovery scene (said on stderr) that renders.
# change:      a very fine solid octree lit by shadow rays (passes of 10-30 s on two cores): an
#              orbit during a pass is shown within 0.3 s (the pass stopped, a preview rendered;
#              OC_VIEWER_LOG_PASSES times each shown pass).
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
export XDG_STATE_HOME="$work/state"  # the viewer's recent-models file, not into ~
xvfb() { xvfb-run -a -s "-screen 0 1280x800x24" "$@"; }
# The fixed start state of every run: CPU, small, 2 samples per pixel.
common=(--backend cpu --size 480x360 --spp 2)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
check() { "$@" || fail "$*"; }
# Waits (up to 30 s) for the window of the viewer started as process $1 and focuses it: sets
# $wid (the caller's, when it declared it local); a missing window fails, stops the viewer and
# returns 1.
viewer_window() {
  wid=$(timeout 30 xdotool search --sync --onlyvisible --name '^octocloud' | head -1)
  if [ -z "$wid" ]; then
    fail "no viewer window"
    kill "$1"
    return 1
  fi
  xdotool windowfocus --sync "$wid"
}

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
  # With the panel: the window is the image plus the panel at the left and the status line over
  # the image; the image itself is uncovered (the same pixels as the image-only screenshot).
  xvfb "$bin" view "${common[@]}" --frames 4 --screenshot "$work/panel.png" --screenshot-panel \
    > /dev/null 2>&1 || fail "view --screenshot-panel failed"
  check $png uncovered panel.png view.png 0
  check $png size panel.png 786 382
  # High-DPI: at Xft.dpi 192 (content scale 2) the panel and the status line are twice as large
  # (an image wide enough that the panel's 45% cap does not bind at either scale).
  local wide=(--backend cpu --size 760x300 --spp 2)
  xvfb "$bin" view "${wide[@]}" --frames 2 --screenshot "$work/wide.png" \
    > /dev/null 2>&1 || fail "view --size 760x300 failed"
  xvfb "$bin" view "${wide[@]}" --frames 2 --screenshot "$work/wide1x.png" \
    --screenshot-panel > /dev/null 2>&1 || fail "view --size 760x300 --screenshot-panel failed"
  xvfb-run -a -s "-screen 0 1600x900x24 -noreset" bash -c "$py '$here/x_set_dpi.py' 192 &&
    '$bin' view ${wide[*]} --frames 2 --screenshot '$work/wide2x.png' --screenshot-panel" \
    > /dev/null 2>&1 || fail "view at 192 dpi failed"
  check $png uncovered wide1x.png wide.png 0
  check $png uncovered wide2x.png wide.png 0
  local m1 m2 l1 t1 l2 t2
  m1=$($png uncovered wide1x.png wide.png 0 | sed -n 's/^left \([0-9]*\) top \([0-9]*\).*/\1 \2/p')
  m2=$($png uncovered wide2x.png wide.png 0 | sed -n 's/^left \([0-9]*\) top \([0-9]*\).*/\1 \2/p')
  echo "panel and status (px): $m1 at 96 dpi, $m2 at 192 dpi"
  read -r l1 t1 <<< "$m1"
  read -r l2 t2 <<< "$m2"
  [ "${l2:-0}" -eq $((2 * ${l1:-0})) ] && [ "${t2:-0}" -eq $((2 * ${t1:-0})) ] ||
    fail "the panel did not scale with the content scale"
  # The count AOV in the viewer: viridis of the CLI's values (same seed and size), with the legend.
  xvfb "$bin" view "${common[@]}" --aov count --frames 4 --screenshot "$work/count.png" \
    > /dev/null 2>&1 || fail "view --aov count failed"
  "$bin" render "${common[@]}" --aov count --out "$work/count.pfm" > /dev/null 2>&1 ||
    fail "render --aov count failed"
  check $png colormap count.png count.pfm
  check $png model_inside count.png 0.03
  xvfb "$bin" view "${common[@]}" --aov count --frames 4 --screenshot "$work/count-panel.png" \
    --screenshot-panel > /dev/null 2>&1 || fail "view --aov count --screenshot-panel failed"
  check $png legend count-panel.png 22
  # Transmittance of the physical medium: colours follow the values too.
  xvfb "$bin" view "${common[@]}" "${phys[@]}" --aov transmittance --frames 4 \
    --screenshot "$work/trans.png" > /dev/null 2>&1 || fail "view --aov transmittance failed"
  "$bin" render "${common[@]}" "${phys[@]}" --aov transmittance --out "$work/trans.pfm" \
    > /dev/null 2>&1 || fail "render --aov transmittance failed"
  check $png colormap trans.png trans.pfm 1
  [ ! -e imgui.ini ] || fail "imgui.ini was written into the working folder"
}

# ---- interactive: runs inside one Xvfb --------------------------------------------------------
interactive_inner() {
  local shots="$work/shots"
  mkdir -p "$shots"
  "$bin" view "${common[@]}" --screenshot-dir "$shots" > out.txt 2> err.txt &
  local pid=$!
  local wid
  viewer_window "$pid" || return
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
  sleep 1.5  # a pass in flight at the old view ends first (slower on a loaded machine)
  shot reset
  check $png same start.png reset.png 0
  # F frames the model (the start view is not framed).
  xdotool key f
  sleep 1.5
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
  # The image beside the panel: 400 - 45% (180) by 300 - the status line (22).
  check $png size resized.png 220 278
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

# ---- layout: runs inside one Xvfb --------------------------------------------------------------
# Starts the viewer (extra arguments appended), waits for its window; sets $pid, $wid, $shots.
start_viewer() {
  shots="$work/shots-$1"
  shift
  mkdir -p "$shots"
  "$bin" view --backend cpu --size 480x360 --screenshot-dir "$shots" "$@" > out.txt 2> err.txt &
  pid=$!
  viewer_window "$pid" || return 1
  n=0
}
# Presses the keys $2 (P or shift+p) and waits until a screenshot with $3 spp lands, rendered with
# the whole light cache (not "-shadow-rays" or "-light-cache-K", while it is made); leaves it as
# $work/$1.png.
snap() {
  local name=$1 keys=$2 spp=$3 f tries
  for tries in $(seq 1 60); do
    n=$((n + 1))
    xdotool key "$keys"
    for _ in $(seq 1 100); do
      f=$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)
      [ "$f" -ge "$n" ] && break
      sleep 0.1
    done
    f=$(ls -t "$shots"/octocloud-*.png 2>/dev/null | head -1)
    if [ -z "$f" ]; then fail "no screenshot for $name"; return; fi
    if [[ "$f" == *-${spp}spp.png || "$f" == *-${spp}spp-[0-9]*.png ]]; then
      cp "$f" "$work/$name.png"
      return
    fi
    sleep 0.3
  done
  fail "no finished image for $name"
}
stop_viewer() {
  xdotool key Escape
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    fail "Esc did not quit"
    kill "$pid"
  fi
  wait "$pid" || fail "viewer exited with $? after Esc"
}

layout_inner() {
  start_viewer layout --aov count --spp 1 || return
  local size w h iw ih left top
  for size in 640x480 1280x720 320x240 1000x700; do
    w=${size%x*}
    h=${size#*x}
    xdotool windowsize "$wid" "$w" "$h"
    # Until the first pass at the new size ends, the last image is shown stretched (and a
    # screenshot would be that one): wait for it on a loaded machine too.
    sleep 3
    snap "img-$size" p 1
    snap "win-$size" shift+p 1
    check $png size "win-$size.png" "$w" "$h"
    read -r left top < <($png uncovered "win-$size.png" "img-$size.png" 0 |
      sed -n 's/^left \([0-9]*\) top \([0-9]*\).*/\1 \2/p')
    $png uncovered "win-$size.png" "img-$size.png" 0 || fail "$size: the image is covered"
    echo "$size: panel $left px, status $top px"
    # Docked: the panel takes a share of the width, at most 45%; the image the rest.
    [ "${left:-0}" -ge $((w / 10)) ] && [ "${left:-0}" -le $((w * 45 / 100)) ] ||
      fail "$size: panel width $left outside 10-45% of $w"
    # The whole model is in the image (the start view backs off for a narrow image).
    check $png model_inside "img-$size.png" 0.02
    check $png legend "win-$size.png" "$top"
  done
  # Back to a size seen before (after 320x240): the same layout and image as then.
  xdotool windowsize "$wid" 640 480
  sleep 3
  snap regrown p 1
  check $png same img-640x480.png regrown.png 0
  # Tab hides every part of the UI: the image is the whole window; Tab again brings it back.
  xdotool key Tab
  sleep 3
  snap hidden p 1
  check $png size hidden.png 640 480
  check $png model_inside hidden.png 0.02
  xdotool key Tab
  sleep 0.5
  # The collapse button (top-left of the panel) leaves a thin strip; its button opens it again.
  xdotool mousemove --window "$wid" 17 17 click 1
  sleep 0.8
  snap collapsed p 1
  read -r iw ih < <($png dims collapsed.png)
  echo "collapsed: image ${iw}x${ih}"
  [ "${iw:-0}" -ge 600 ] && [ "${iw:-0}" -lt 640 ] || fail "collapse: image width $iw, expected 600-639"
  xdotool mousemove --window "$wid" 14 17 click 1
  sleep 0.8
  snap expanded p 1
  check $png same img-640x480.png expanded.png 0
  # (The splitter's drag is not driven here: under Xvfb an xdotool drag on it did not move it,
  # unexplained; its clamping is a unit test, gui.logic.PanelLayout.SplitterDragIsClamped.)
  stop_viewer
}

# ---- taps: runs inside one Xvfb ---------------------------------------------------------------
taps_inner() {
  OC_VIEWER_SLOW_FRAME_MS=400 start_viewer taps --spp 2 || return
  snap start p 2
  # W tapped: press and release a few ms apart, inside one 400 ms frame.
  xdotool key --delay 5 w
  sleep 1
  snap boxes p 2
  check $png overlay start.png boxes.png
  xdotool key --delay 5 w
  sleep 1
  snap no_boxes p 2
  check $png same start.png no_boxes.png 0
  # Two taps in one frame are two presses: V V goes from beauty past count to transmittance.
  xdotool key --delay 5 v v
  sleep 1.5
  snap trans p 2
  check $png differ start.png trans.png 0.05
  stop_viewer
}

# ---- fixmodel: a bad model, then the right path typed with fast taps into the focused field ---
fixmodel_inner() {
  printf 'this is not a mesh\n' > "$work/bad.obj"
  OC_VIEWER_SLOW_FRAME_MS=300 start_viewer fixmodel --spp 2 --model "$work/bad.obj" || return
  sleep 2
  local name
  name=$(xdotool getwindowname "$wid")
  [[ "$name" == *bunny* ]] && fail "the bunny is shown before it was typed: $name"
  grep -q "not an OBJ file" err.txt || fail "stderr does not say what is wrong: $(cat err.txt)"
  # Each key pressed and released a few ms apart, inside one 300 ms frame.
  xdotool key --delay 5 ctrl+a
  xdotool type --delay 5 "$here/../../assets/bunny.obj"
  xdotool key --delay 5 Return
  local t
  for t in $(seq 1 150); do
    name=$(xdotool getwindowname "$wid")
    [[ "$name" == *bunny.obj* ]] && break
    sleep 0.1
  done
  [[ "$name" == *bunny.obj* ]] || fail "the typed path did not open the bunny (title: $name)"
  xdotool key Escape  # the field may still hold the keyboard: the first Esc leaves it
  sleep 0.7
  stop_viewer
}

# ---- confirm: an expensive resolution asks before it builds ----------------------------------
confirm_inner() {
  start_viewer confirm --spp 2 || return
  sleep 2.5
  snap before p 2
  # 480x360 with the docked panel at the default scale: the resolution slider spans x 110-196 at
  # y 103 of the window (a screenshot of this layout shows it there); its left end is the finest.
  xdotool mousemove --window "$wid" 112 103 click 1
  sleep 1.5
  grep -q "waiting for Build or Cancel" out.txt || fail "no question before an expensive build: $(cat out.txt)"
  grep -q "Up to .* leaves, up to .* GiB" out.txt || fail "the question gives no estimate: $(cat out.txt)"
  xdotool mousemove --window "$wid" 600 250
  xdotool key Escape  # closes the question: Cancel
  sleep 1
  kill -0 "$pid" 2>/dev/null || fail "Esc on the question closed the viewer"
  snap after p 2
  check $png same before.png after.png 0
  stop_viewer
}

# ---- undo: Ctrl+Z takes a resolution change back, Ctrl+Shift+Z brings it again ----------------
undo_inner() {
  start_viewer undo --spp 2 || return
  sleep 2.5
  snap before p 2
  # The resolution slider (x 110-196 at y 103, as in confirm; its label "resolution" right of it):
  # near its coarse end, a cheap build.
  xdotool mousemove --window "$wid" 188 103 click 1
  sleep 2.5
  snap changed p 2
  check $png differ before.png changed.png 0.001
  xdotool mousemove --window "$wid" 400 250
  xdotool key ctrl+z
  sleep 2.5
  grep -q "octocloud: undo" out.txt || fail "Ctrl+Z: no undo ($(cat out.txt))"
  snap undone p 2
  check $png same before.png undone.png 0
  xdotool key ctrl+shift+z
  sleep 2.5
  grep -q "octocloud: redo" out.txt || fail "Ctrl+Shift+Z: no redo ($(cat out.txt))"
  snap redone p 2
  check $png same changed.png redone.png 0
  stop_viewer
}

# ---- wait: an orbit while a long light cache is being made shows within a second --------------
# Presses P and waits (at most 2 s) for the new screenshot; prints its path.
grab() {
  local before f
  before=$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)
  xdotool key p
  for _ in $(seq 1 200); do
    f=$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)
    [ "$f" -gt "$before" ] && break
    sleep 0.01
  done
  ls -t "$shots"/octocloud-*.png 2>/dev/null | head -1
}
# The light-cache note of a screenshot's name: shadow-rays, light-cache-K, or "" (the whole cache).
# (Names: ...-<spp>spp[-<note>][-<n>].png, n numbering shots of the same second.)
note_of() {
  local b re='^-(shadow-rays|light-cache-[0-9]+)(-[0-9]+)?$'
  b=$(basename "$1" .png)
  b=${b#*spp}
  if [[ "$b" =~ $re ]]; then echo "${BASH_REMATCH[1]}"; fi
}
wait_inner() {
  # One sample per pixel: the images compared have the same spp and seed, so only the camera (or
  # the cache's level, kept the same below) can make them differ.
  start_viewer wait --spp 1 --light-cache-samples 4096 || return
  xdotool mousemove --window "$wid" 420 200
  local first="" note="" t_start shown=""
  t_start=$(date +%s.%N)
  # The image shows at once, lit by shadow rays or the cache's first levels (1, 4, 16, ...
  # samples a leaf); then wait for the level of 1024 samples, which the refinement to 4096 keeps
  # for many seconds: the orbit below happens during that build, at a level that stays.
  for _ in $(seq 1 150); do
    first=$(grab)
    note=$(note_of "$first")
    if [ -z "$shown" ] && [[ "$first" == *-1spp* ]] && [ -n "$note" ]; then
      shown="$(basename "$first") after $($py -c "print(f'{$(date +%s.%N) - $t_start:.2f}')") s"
    fi
    [[ "$first" == *-1spp* ]] && [ "$note" = light-cache-1024 ] && $png varied "$first" > /dev/null 2>&1 && break
    sleep 0.2
  done
  echo "first image: $shown"
  [ -n "$shown" ] || fail "no image marked as made while the light cache is (shadow rays or a level)"
  [ "$note" = light-cache-1024 ] || { fail "no image at the cache's level 1024 ($first)"; stop_viewer; return; }
  echo "level 1024 shown after $($py -c "print(f'{$(date +%s.%N) - $t_start:.2f}')") s"
  cp "$first" before.png
  # Orbit: a left drag over the image.
  xdotool mousemove --window "$wid" 380 200 mousedown 1
  for i in $(seq 1 10); do xdotool mousemove --window "$wid" $((380 + 8 * i)) $((200 + 2 * i)); sleep 0.02; done
  xdotool mouseup 1
  local t0 t1 f changed=""
  t0=$(date +%s.%N)
  while :; do
    f=$(grab)
    t1=$(date +%s.%N)
    if [[ "$f" == *-1spp* ]] && [ "$(note_of "$f")" = "$note" ] &&
      $png differ before.png "$f" 0.05 > /dev/null 2>&1; then
      changed=$f
      break
    fi
    $py -c "import sys; sys.exit(0 if $t1 - $t0 < 1.0 else 1)" || break
  done
  local dt
  dt=$($py -c "print(f'{$t1 - $t0:.3f}')")
  if [ -n "$changed" ]; then
    echo "the orbit showed after ${dt} s ($(basename "$changed"), before: $(basename "$first"))"
    $py -c "import sys; sys.exit(0 if $t1 - $t0 < 1.0 else 1)" || fail "the orbit took ${dt} s to show"
  else
    fail "the orbit did not change the image within 1 s (${dt} s; last $(basename "$f"), before $(basename "$first"))"
  fi
  # Esc while the cache is still being refined quits at once.
  [ -n "$(note_of "$(grab)")" ] || fail "the cache was done already: Esc was not tested during a build"
  local q0
  q0=$(date +%s.%N)
  stop_viewer
  echo "Esc quit after $($py -c "print(f'{$(date +%s.%N) - $q0:.2f}')") s"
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

# ---- turntable: T spins the view, and the image follows on the CPU backend -------------------
turntable_inner() {
  local shots="$work/shots"
  mkdir -p "$shots"
  "$bin" view "${common[@]}" --screenshot-dir "$shots" > out.txt 2> err.txt &
  local pid=$!
  local wid
  viewer_window "$pid" || return
  xdotool mousemove --window "$wid" 420 200
  local n=0
  # P, then the new screenshot (whatever its spp) as $work/$1.png.
  grab() {
    local f
    n=$((n + 1))
    xdotool key p
    for _ in $(seq 1 100); do
      [ "$(ls "$shots"/octocloud-*.png 2>/dev/null | wc -l)" -ge "$n" ] && break
      sleep 0.05
    done
    f=$(ls -t "$shots"/octocloud-*.png 2>/dev/null | head -1)
    [ -n "$f" ] && cp "$f" "$work/$1.png"
  }
  sleep 3  # the start image, finished
  grab still
  xdotool key t
  sleep 0.5
  grab spin1
  sleep 0.5
  grab spin2
  # Half a second of the turntable has changed the picture, and it keeps changing.
  check $png differ still.png spin1.png 0.01
  check $png differ spin1.png spin2.png 0.01
  xdotool key t
  xdotool key Escape
  wait "$pid" || fail "the viewer exited with $?"
}

# ---- interrupt: Esc during a pass of seconds quits at once ------------------------------------
interrupt_inner() {
  "$bin" view --backend cpu --scene "$here/../../assets/scenes/bunny-cloud.json" --size 1280x720 \
    > out.txt 2> err.txt &
  local pid=$!
  local wid
  viewer_window "$pid" || return
  sleep 10  # the octree built, passes running (each seconds long on two cores)
  xdotool mousemove --window "$wid" 900 300
  local t0 t1
  t0=$(date +%s.%N)
  xdotool key Escape
  local i
  for i in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
  t1=$(date +%s.%N)
  if kill -0 "$pid" 2>/dev/null; then
    fail "Esc during a pass did not quit within 5 s"
    kill "$pid"
  fi
  wait "$pid" || fail "the viewer exited with $?"
  local took
  took=$(python3 -c "print(f'{$t1 - $t0:.2f}')")
  echo "Esc during a pass: quit after $took s"
  python3 -c "import sys; sys.exit(0 if $t1 - $t0 < 0.6 else 1)" || fail "Esc took $took s (over 0.6 s)"
  # Seconds of samples were on screen: the view's scene is saved and said, and it renders.
  local rec="$XDG_STATE_HOME/octocloud/recovery-scene.json"
  grep -q "the view is saved in $rec" err.txt || fail "quitting with samples on screen said nothing of a recovery scene"
  [ -s "$rec" ] || fail "no recovery scene at $rec"
  "$bin" render --backend cpu --scene "$rec" --size 32x24 --spp 1 --out rec.png > /dev/null 2>&1 ||
    fail "the recovery scene does not render"
}

# ---- change: an orbit during a pass of many seconds shows within 0.3 s ------------------------
change_inner() {
  # A very fine solid octree lit by shadow rays: one full-size pass takes 10-30 s on two cores.
  OC_VIEWER_LOG_PASSES=1 "$bin" view --backend cpu --res 0.003 --fill solid --light-cache off \
    --size 640x480 > out.txt 2> err.txt &
  local pid=$!
  local wid
  viewer_window "$pid" || return
  xdotool mousemove --window "$wid" 500 240
  # The first pass shown (the octree built); the second, seconds long, is then running.
  local i
  for i in $(seq 1 1200); do grep -q "pass shown" out.txt && break; sleep 0.1; done
  grep -q "pass shown" out.txt || { fail "no pass shown within 120 s"; kill "$pid"; return; }
  sleep 1
  local first
  first=$(grep "pass shown" out.txt | head -1)
  # Timed by the viewer from the moment it sees the view change (OC_VIEWER_LOG_PASSES) to the
  # first shown pass of a moved view: what the user waits for, without xdotool's own latency.
  local shown=""
  xdotool mousemove --window "$wid" 500 240 mousedown 1
  for i in $(seq 1 5); do xdotool mousemove --window "$wid" $((500 + 12 * i)) 240; sleep 0.02; done
  xdotool mouseup 1
  for i in $(seq 1 100); do
    shown=$($py - "${first##*eye }" out.txt <<'PY'
import sys
eye0, changed, seen = sys.argv[1].split(), None, False
for line in open(sys.argv[2]):
    seen = seen or "pass shown at" in line  # the change before the first pass is the start's
    if changed is None and seen and "view changed at" in line:
        changed = float(line.split("view changed at ")[1])
    elif changed is not None and "pass shown at" in line and line.split("eye ")[1].split() != eye0:
        t = float(line.split("pass shown at ")[1].split(":")[0])
        print(f"{t - changed:.3f} {line.strip()}")
        break
PY
)
    [ -n "$shown" ] && break
    sleep 0.05
  done
  grep "pass \(stopped\|shown\)\|view changed" out.txt | head -8
  if [ -z "$shown" ]; then
    fail "the orbit during a long pass was not shown within 5 s"
  else
    echo "the orbit during a long pass showed ${shown%% *} s after the view changed: ${shown#* }"
    $py -c "import sys; sys.exit(0 if ${shown%% *} < 0.3 else 1)" ||
      fail "the orbit took ${shown%% *} s to show (over 0.3 s)"
  fi
  kill "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

# ---- escape: Esc in an open combo box closes it and keeps the viewer; Esc again quits -------
escape_inner() {
  # 640x480 with the docked panel at the default scale: the Cloud section's "lighting" combo
  # sits at (80, 315) of the window (a screenshot of this layout shows it there).
  "$bin" view --backend cpu --size 640x480 --spp 2 > out.txt 2> err.txt &
  local pid=$!
  local wid
  viewer_window "$pid" || return
  sleep 2
  xdotool mousemove --window "$wid" 80 315 click 1
  sleep 0.8
  xdotool key Escape
  sleep 1
  kill -0 "$pid" 2>/dev/null || fail "Esc with the combo box open closed the viewer"
  xdotool mousemove --window "$wid" 600 250
  xdotool key Escape
  local t
  for t in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    fail "Esc with nothing open did not quit"
    kill "$pid"
  fi
  wait "$pid" || fail "the viewer exited with $?"
}

case $part in
  frames) frames_part ;;
  interactive)
    # Re-enter this script inside one Xvfb so that xdotool talks to the viewer's display.
    xvfb bash "$here/$(basename "$0")" interactive-inner "$bin" "$py"
    exit $? ;;
  interactive-inner) interactive_inner ;;
  layout | taps | fixmodel | confirm | undo | wait | turntable | escape | interrupt | change)
    xvfb bash "$here/$(basename "$0")" "$part-inner" "$bin" "$py"
    exit $? ;;
  layout-inner) layout_inner ;;
  taps-inner) taps_inner ;;
  fixmodel-inner) fixmodel_inner ;;
  confirm-inner) confirm_inner ;;
  undo-inner) undo_inner ;;
  wait-inner) wait_inner ;;
  turntable-inner) turntable_inner ;;
  escape-inner) escape_inner ;;
  interrupt-inner) interrupt_inner ;;
  change-inner) change_inner ;;
  errors) errors_part ;;
  *) echo "usage: $0 frames|interactive|layout|taps|fixmodel|confirm|undo|wait|turntable|escape|interrupt|change|errors OCTOCLOUD [PYTHON]"; exit 2 ;;
esac
if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed ($part)"
