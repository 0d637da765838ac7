#!/usr/bin/env bash
# A render split into independent jobs and merged (`render --tile`, `--spp-range`, `merge`),
# the jobs run by GNU parallel as a scheduler would run them: tiles merged equal the whole render
# bit for bit, sample ranges merged equal it to float rounding, parts that do not fit together
# are refused with a clear message.
#   split_merge_test.sh OCTOCLOUD ASSET_DIR      (OC_SPLIT_BACKEND=cuda: the CUDA backend)
set -u
bin=$1
assets=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() {
  fail=$((fail + 1))
  echo "FAIL: $*"
}
command -v parallel >/dev/null || { echo "GNU parallel not found: scripts/setup.sh installs it (scripts/packages.txt)"; exit 1; }

# The bundled bunny scene with the light cache (the cache must be the same in every part), odd
# sizes (bands of unequal height), 7 spp (the CPU's passes of several samples).
# OC_SPLIT_BACKEND=cuda runs the same on the GPU.
base=(--model "$assets/bunny.obj" --size 37x23 --spp 7 --backend "${OC_SPLIT_BACKEND:-cpu}")
common=("${base[@]}" --res 0.03 --seed 11)

# Same float32 values (bit for bit) or close to float rounding: cmp_pfm A B exact|close.
cmp_pfm() {
  python3 - "$1" "$2" "$3" <<'EOF'
import struct, sys
def read(p):
    with open(p, 'rb') as f:
        data = f.read()
    parts = data.split(b'\n', 3)
    assert parts[0] == b'PF', p
    w, h = map(int, parts[1].split())
    body = parts[3]
    assert len(body) == w * h * 12, (p, len(body))
    return w, h, struct.unpack('<%df' % (w * h * 3), body)
wa, ha, a = read(sys.argv[1])
wb, hb, b = read(sys.argv[2])
if (wa, ha) != (wb, hb):
    sys.exit('sizes differ: %dx%d vs %dx%d' % (wa, ha, wb, hb))
if sys.argv[3] == 'exact':
    bad = [i for i in range(len(a)) if struct.pack('<f', a[i]) != struct.pack('<f', b[i])]
    if bad:
        sys.exit('%d values differ, first at %d: %r vs %r' % (len(bad), bad[0], a[bad[0]], b[bad[0]]))
else:
    worst = max(abs(x - y) / max(abs(y), 1e-30) for x, y in zip(a, b) if x != y) if a != b else 0.0
    if worst > 4e-7:  # a few float ulps: the mean of means rounds once more
        sys.exit('largest relative difference %g' % worst)
    nonzero = sum(1 for y in b if y != 0)
    if nonzero < len(b) // 2:
        sys.exit('the image is mostly black (%d of %d values non-zero)' % (nonzero, len(b)))
EOF
}

# The whole render, once for the report's cloud (light cache) and once for the physical medium.
for variant in cache physical; do
  extra=(--light-cache on)
  [ $variant = physical ] && extra=(--medium physical --sigma-t 8 --max-volume-bounces 8)
  "$bin" render "${common[@]}" "${extra[@]}" --out "$tmp/$variant-whole.pfm" 2>"$tmp/err" >/dev/null ||
    bad "$variant: whole render: $(tail -c 300 "$tmp/err")"

  # Five tiles (bands of 4 and 5 rows), run by GNU parallel as five independent jobs.
  parallel -j 2 --halt now,fail=1 "$bin" render "${common[@]}" "${extra[@]}" --tile {}/5 \
    --out "$tmp/$variant-tile-{}.pfm" ::: 0 1 2 3 4 2>"$tmp/err" >/dev/null &&
    ok || bad "$variant: tiles under parallel: $(tail -c 300 "$tmp/err")"
  [ -s "$tmp/$variant-tile-3.pfm.json" ] && grep -q '"tile"' "$tmp/$variant-tile-3.pfm.json" &&
    ok || bad "$variant: a tile has no description beside it"
  "$bin" merge --out "$tmp/$variant-tiles.pfm" "$tmp/$variant"-tile-{4,2,0,3,1}.pfm 2>"$tmp/err" >/dev/null &&
    ok || bad "$variant: merge tiles: $(tail -c 300 "$tmp/err")"
  msg=$(cmp_pfm "$tmp/$variant-tiles.pfm" "$tmp/$variant-whole.pfm" exact 2>&1) &&
    ok || bad "$variant: tiles merged differ from the whole render: $msg"

  # Three sample ranges (0..1, 2..4, 5..6), again as parallel jobs.
  parallel -j 2 --halt now,fail=1 "$bin" render "${common[@]}" "${extra[@]}" --spp-range {} \
    --out "$tmp/$variant-spp-{#}.pfm" ::: 0:2 2:5 5:7 2>"$tmp/err" >/dev/null &&
    ok || bad "$variant: sample ranges under parallel: $(tail -c 300 "$tmp/err")"
  "$bin" merge --out "$tmp/$variant-spp.pfm" "$tmp/$variant"-spp-{1,2,3}.pfm 2>"$tmp/err" >/dev/null &&
    ok || bad "$variant: merge sample ranges: $(tail -c 300 "$tmp/err")"
  msg=$(cmp_pfm "$tmp/$variant-spp.pfm" "$tmp/$variant-whole.pfm" close 2>&1) &&
    ok || bad "$variant: sample ranges merged differ from the whole render: $msg"
  grep -q '"spp": 7' "$tmp/$variant-spp.pfm.json" && ok || bad "$variant: merged spp not recorded as 7"
done

# Tiles times sample ranges: two bands, the top one in two ranges; and a merged image merges again.
"$bin" render "${common[@]}" --light-cache on --tile 0/2 --spp-range 0:3 --out "$tmp/m-a.pfm" 2>/dev/null >/dev/null
"$bin" render "${common[@]}" --light-cache on --tile 0/2 --spp-range 3:7 --out "$tmp/m-b.pfm" 2>/dev/null >/dev/null
"$bin" render "${common[@]}" --light-cache on --tile 1/2 --out "$tmp/m-c.pfm" 2>/dev/null >/dev/null
"$bin" merge --partial --out "$tmp/m-top.pfm" "$tmp/m-a.pfm" "$tmp/m-b.pfm" 2>"$tmp/err" >/dev/null || bad "merge top: $(cat "$tmp/err")"
"$bin" merge --out "$tmp/m.pfm" "$tmp/m-top.pfm" "$tmp/m-c.pfm" 2>"$tmp/err" >/dev/null || bad "merge again: $(cat "$tmp/err")"
msg=$(cmp_pfm "$tmp/m.pfm" "$tmp/cache-whole.pfm" close 2>&1) && ok || bad "tiles x ranges: $msg"

# Refusals: one line on stderr naming the problem, exit 1, nothing written.
expect_refusal() {  # expect_refusal "what" "pattern" args...
  local what=$1 pattern=$2
  shift 2
  rm -f "$tmp/x.pfm"
  timeout 60 "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 1 ] && [ "$(grep -c . "$tmp/err")" -eq 1 ] && grep -qiE -- "$pattern" "$tmp/err" &&
    [ ! -e "$tmp/x.pfm" ]; then
    ok
  else
    bad "$what: exit $rc, stderr: $(head -c 400 "$tmp/err")"
  fi
}
expect_refusal "a tile missing" "rows 13\.\.17 have 0 of the samples 0\.\.6.*missing" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,1,2,4}.pfm
expect_refusal "the last tile missing" "cover rows 0\.\.17 of the image's 23 \(a tile is missing" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,1,2,3}.pfm
expect_refusal "a tile twice" "overlap" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,1,2,3,4}.pfm "$tmp/m-c.pfm"
expect_refusal "parts of different renders" "different renders: render\.scene\." \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,1}.pfm "$tmp"/physical-tile-{2,3,4}.pfm
"$bin" render "${base[@]}" --res 0.03 --light-cache on --seed 12 --tile 1/5 --out "$tmp/seed12.pfm" 2>/dev/null >/dev/null
expect_refusal "another seed" "render\.scene\.seed: 11 vs 12" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,2,3,4}.pfm "$tmp/seed12.pfm"
"$bin" render "${base[@]}" --seed 11 --light-cache on --res 0.05 --tile 1/5 --out "$tmp/res.pfm" 2>/dev/null >/dev/null
expect_refusal "another octree" "render\.octree" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-tile-{0,2,3,4}.pfm "$tmp/res.pfm"
expect_refusal "a gap in the samples" "have 4 of the samples 0\.\.6" \
  merge --out "$tmp/x.pfm" "$tmp"/cache-spp-{1,3}.pfm
cp "$tmp/cache-tile-0.pfm" "$tmp/lone.pfm"
expect_refusal "no description" "lone\.pfm\.json: cannot open the part description" \
  merge --out "$tmp/x.pfm" "$tmp/lone.pfm"
head -c 200 "$tmp/cache-tile-1.pfm" >"$tmp/cut.pfm"
cp "$tmp/cache-tile-1.pfm.json" "$tmp/cut.pfm.json"
expect_refusal "a truncated part" "truncated" \
  merge --out "$tmp/x.pfm" "$tmp/cache-tile-0.pfm" "$tmp/cut.pfm" "$tmp"/cache-tile-{2,3,4}.pfm
expect_refusal "a PNG part" "linear" merge --out "$tmp/x.pfm" "$tmp/a.png"
expect_refusal "a tile to PNG" "linear|\.pfm" render "${common[@]}" --tile 0/2 --out "$tmp/x.png"
expect_refusal "bad tile" "--tile expects I/N" render "${common[@]}" --tile 5/5 --out "$tmp/x.pfm"
expect_refusal "bad tile text" "--tile expects I/N" render "${common[@]}" --tile 1-5 --out "$tmp/x.pfm"
expect_refusal "more tiles than rows" "more tiles than the image's 23 rows" render "${common[@]}" --tile 0/24 --out "$tmp/x.pfm"
expect_refusal "bad range" "--spp-range expects A:B" render "${common[@]}" --spp-range 4:4 --out "$tmp/x.pfm"
expect_refusal "range past --spp" "goes past --spp 7" render "${common[@]}" --spp-range 5:9 --out "$tmp/x.pfm"

echo "split_merge_test: $pass passed, $fail failed"
[ $fail -eq 0 ]
