#!/usr/bin/env bash
# Command-line behaviour through the real binary: bad input gives one clear line on stderr and
# exit code 1 or 2 (never a crash, a hang or a huge allocation); good input writes what it says.
#   cli_test.sh OCTOCLOUD TEST_DATA_DIR ASSET_DIR
set -u
bin=$1
assets=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
bunny="$assets/bunny.obj"
small=(--size 16x12 --spp 1 --backend cpu)

expect_error() {  # expect_error "what" "pattern in stderr" args...
  local what=$1 pattern=$2
  shift 2
  timeout 60 "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  local lines
  lines=$(grep -c . "$tmp/err")
  if { [ $rc -eq 1 ] || [ $rc -eq 2 ]; } && [ "$lines" -eq 1 ] && grep -qiE -- "$pattern" "$tmp/err"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $what: exit $rc, stderr: $(head -c 400 "$tmp/err")"
  fi
}
expect_last_error() {  # expect_last_error "what" "pattern in stderr's last line" args...: exit 1
  local what=$1 pattern=$2
  shift 2
  timeout 60 "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ $rc -eq 1 ] && tail -n 1 "$tmp/err" | grep -qiE -- "^octocloud: .*($pattern)"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $what: exit $rc, stderr: $(tail -c 400 "$tmp/err")"
  fi
}
expect_ok() {  # expect_ok "what" args...
  local what=$1
  shift
  if timeout 300 "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $what: exit $?, stderr: $(head -c 400 "$tmp/err")"
  fi
}

# Files.
: >"$tmp/empty.obj"
: >"$tmp/empty.ply"
head -c 3000 /dev/urandom >"$tmp/garbage.ply"
head -c 3000 /dev/urandom >"$tmp/garbage.obj"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\x00\x00' >"$tmp/truncated.ply"
printf 'v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n' >"$tmp/nan.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' >"$tmp/range.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' >"$tmp/notris.obj"
printf 'ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n' >"$tmp/huge.ply"
echo '{ "model": "bunny.obj", ' >"$tmp/bad.json"
echo '{ "model": "'"$bunny"'", "cloud": {"alpah": 0.3} }' >"$tmp/typo.json"
echo '{ "model": "'"$bunny"'", "spp": -4 }' >"$tmp/negspp.json"
echo '{ "model": "'"$bunny"'", "cloud": 5 }' >"$tmp/cloud5.json"
echo '{ "model": "'"$bunny"'", "size": [4294967312, 12] }' >"$tmp/bigsize.json"

expect_error "missing model" "no such|not found|cannot open|does not exist" render --model "$tmp/nope.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "empty obj" "empty|no triangles|no faces" render --model "$tmp/empty.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "empty ply" "empty|magic|ply" render --model "$tmp/empty.ply" --out "$tmp/a.png" "${small[@]}"
expect_error "garbage ply" "ply|magic|header" render --model "$tmp/garbage.ply" --out "$tmp/a.png" "${small[@]}"
expect_error "garbage obj" "obj|binary|text" render --model "$tmp/garbage.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "truncated ply" "truncated|too short" render --model "$tmp/truncated.ply" --out "$tmp/a.png" "${small[@]}"
expect_error "non-finite coordinate" "finite|nan" render --model "$tmp/nan.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "index out of range" "range|index" render --model "$tmp/range.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "no triangles" "no triangles|no faces" render --model "$tmp/notris.obj" --out "$tmp/a.png" "${small[@]}"
expect_error "huge vertex count" "truncated|too short|exceeds|count" render --model "$tmp/huge.ply" --out "$tmp/a.png" "${small[@]}"
expect_error "unknown extension" "unsupported|format" render --model "$tmp/x.stl" --out "$tmp/a.png" "${small[@]}"
expect_error "resolution 0" "resolution" render --model "$bunny" --res 0 --out "$tmp/a.png" "${small[@]}"
expect_error "resolution negative" "resolution" render --model "$bunny" --res -0.1 --out "$tmp/a.png" "${small[@]}"
expect_error "resolution nan" "res must be a positive number, got nan" render --model "$bunny" --res nan --out "$tmp/a.png" "${small[@]}"
expect_error "resolution too fine" "too fine" render --model "$bunny" --res 1e-9 --out "$tmp/a.png" "${small[@]}"
expect_error "over the memory budget" "estimated.*MiB.*budget" render --model "$bunny" --res 0.0001 --fill solid --out "$tmp/a.png" "${small[@]}"
# The over-budget message names the finest resolution that fits; that one builds and renders, and
# a slightly finer one is refused.
expect_error "over the budget names the finest that fits" "budget of 2.00 MiB; the finest resolution that fits is --res [0-9.e-]+" render --model "$bunny" --res 0.001 --max-octree-mb 2 --out "$tmp/a.png" "${small[@]}"
finest=$(grep -oE 'the finest resolution that fits is --res [0-9.e-]+' "$tmp/err" | awk '{print $NF}')
expect_ok "the finest resolution named fits" render --model "$bunny" --res "${finest:-missing}" --max-octree-mb 2 --out "$tmp/finest.png" "${small[@]}"
expect_error "finer than the finest named" "over the octree memory budget" render --model "$bunny" --res "$(awk -v r="${finest:-1}" 'BEGIN {print r * 0.9}')" --max-octree-mb 2 --out "$tmp/a.png" "${small[@]}"
expect_error "size 0" "size" render --model "$bunny" --size 0x0 --spp 1 --backend cpu --out "$tmp/a.png"
expect_error "size garbage" "size" render --model "$bunny" --size 12 --spp 1 --backend cpu --out "$tmp/a.png"
expect_error "negative spp" "spp" render --model "$bunny" --spp -4 --size 8x8 --backend cpu --out "$tmp/a.png"
expect_error "zero spp" "spp" render --model "$bunny" --spp 0 --size 8x8 --backend cpu --out "$tmp/a.png"
expect_error "unknown flag" "unknown|extra|not expected|following argument" render --model "$bunny" --frobnicate 3 --out "$tmp/a.png"
expect_error "unknown command" "command|not expected|extra" frobnicate
expect_error "no command" "command" 
expect_error "unknown backend" "backend" render --model "$bunny" --backend vulkan --out "$tmp/a.png" "${small[@]:0:4}"
expect_error "bad eye" "eye" render --model "$bunny" --eye 1,2 --out "$tmp/a.png" "${small[@]}"
expect_error "eye equals target" "eye and target" render --model "$bunny" --eye 0,0,0 --target 0,0,0 --out "$tmp/a.png" "${small[@]}"
expect_error "bad aov" "aov" render --model "$bunny" --aov depth --out "$tmp/a.png" "${small[@]}"
expect_error "bad light-cache" "light-cache" render --model "$bunny" --light-cache maybe --out "$tmp/a.png" "${small[@]}"
expect_error "bad alpha" "alpha" render --model "$bunny" --alpha 1.5 --out "$tmp/a.png" "${small[@]}"
expect_error "bad fill" "fill" render --model "$bunny" --fill hollow --out "$tmp/a.png" "${small[@]}"
expect_error "unsupported output" "unsupported|format" render --model "$bunny" --out "$tmp/a.bmp" "${small[@]}"
expect_error "unwritable output" "cannot write|writ" render --model "$bunny" --out "/nonexistent-dir/a.png" "${small[@]}"
expect_error "bad scene json" "json|scene" render --scene "$tmp/bad.json" --out "$tmp/a.png" "${small[@]}"
expect_error "scene typo" "unknown key" render --scene "$tmp/typo.json" --out "$tmp/a.png" "${small[@]}"
expect_error "negative spp in a scene" "spp must be a whole number" render --scene "$tmp/negspp.json" --out "$tmp/a.png" --size 8x8 --backend cpu
expect_error "section not an object" "cloud must be a JSON object" render --scene "$tmp/cloud5.json" --out "$tmp/a.png" --backend cpu
expect_error "size out of range in a scene" "size" render --scene "$tmp/bigsize.json" --out "$tmp/a.png" --backend cpu
expect_error "up parallel to the view" "up is parallel" render --model "$bunny" --up 0,0,1e20 --eye 0,0,2 --target 0,0,0 --out "$tmp/a.png" "${small[@]}"
expect_error "exposure overflow" "exposure" render --model "$bunny" --exposure 1e39 --out "$tmp/a.png" "${small[@]}"
expect_error "missing scene" "cannot open" render --scene "$tmp/none.json" --out "$tmp/a.png" "${small[@]}"
expect_error "export bad res" "resolution" export-leaves --model "$bunny" --res 0 --out "$tmp/l.csv"
expect_error "export bad ext" "csv|obj" export-leaves --model "$bunny" --res 0.1 --out "$tmp/l.txt"
expect_error "export --boundary to csv" "boundary.*obj" export-leaves --model "$bunny" --res 0.1 --boundary --out "$tmp/l.csv"
if ! "$bin" --version | grep -q "cuda: yes" || ! command -v nvidia-smi >/dev/null 2>&1; then
  expect_error "cuda without a device" "cuda" render --model "$bunny" --backend cuda --out "$tmp/a.png" --size 8x8 --spp 1
fi
expect_error "cuda hidden" "cuda" env CUDA_VISIBLE_DEVICES= "$bin" render --model "$bunny" --backend cuda --out "$tmp/a.png" --size 8x8 --spp 1

# Good input.
expect_ok "render png + stats" render --model "$bunny" --res 0.05 --out "$tmp/ok.png" --stats "$tmp/ok.json" --size 40x30 --spp 2 --backend cpu
expect_ok "huge up vector (normalised in double)" render --model "$bunny" --up 0,1e20,1e20 --eye 0,0,2 --target 0,0,0 --out "$tmp/up.png" "${small[@]}"
expect_ok "render pfm" render --res 0.05 --out "$tmp/ok.pfm" --size 40x30 --spp 1 --backend cpu --aov count --no-jitter
expect_ok "export csv" export-leaves --model "$bunny" --res 0.05 --out "$tmp/leaves.csv"
# Extensions in any case (one check, base/file_extension.h): the writers and the checks agree.
expect_ok "render to X.PNG" render --model "$bunny" --res 0.05 --out "$tmp/UPPER.PNG" "${small[@]}"
if [ -s "$tmp/UPPER.PNG" ] && head -c 8 "$tmp/UPPER.PNG" | grep -q PNG; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: X.PNG not written as PNG"; fi
expect_ok "render to X.Pfm" render --model "$bunny" --res 0.05 --out "$tmp/MIXED.Pfm" "${small[@]}"
expect_ok "export to X.CSV" export-leaves --model "$bunny" --res 0.05 --out "$tmp/LEAVES.CSV"
cp "$bunny" "$tmp/BUNNY.OBJ"
expect_ok "model X.OBJ" render --model "$tmp/BUNNY.OBJ" --res 0.05 --out "$tmp/upper-model.png" "${small[@]}"
expect_ok "export obj" export-leaves --model "$bunny" --res 0.05 --out "$tmp/leaves.obj"
expect_ok "export boundary obj" export-leaves --model "$bunny" --res 0.05 --fill solid --boundary --out "$tmp/boundary.obj"
check() {  # check "what" command...
  if "${@:2}"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi
}
check "png written" test -s "$tmp/ok.png"
# The boundary: quads only, every index within the vertices, each corner written once.
check "boundary obj quads in range" awk '/^v /{v++; k=$2" "$3" "$4; if (k in seen) exit 1; seen[k]=1} /^f /{if (NF != 5) exit 1; for (i = 2; i <= 5; i++) if ($i < 1 || $i > v) exit 1; f++} END{exit !(v > 0 && f > 0)}' "$tmp/boundary.obj"
check "boundary smaller than the boxes" test "$(grep -c '^f ' "$tmp/boundary.obj")" -lt "$(grep -c '^f ' "$tmp/leaves.obj")"
check "png magic" bash -c "head -c 8 '$tmp/ok.png' | od -An -c | grep -q 'P   N   G'"
check "pfm header" bash -c "head -n 2 '$tmp/ok.pfm' | tr '\n' ' ' | grep -q '^PF 40 30 '"
check "pfm size" bash -c "[ \$(stat -c %s '$tmp/ok.pfm') -eq \$(( \$(head -n 3 '$tmp/ok.pfm' | wc -c) + 40 * 30 * 12 )) ]"
for key in backend device width height spp render_seconds samples_per_second camera eye target up fov_y_deg octree \
  resolution fill depth nodes leaves bytes build_seconds root_min root_size; do
  check "stats has $key" grep -q "\"$key\"" "$tmp/ok.json"
done
leaves=$(grep -o '"leaves": [0-9]*' "$tmp/ok.json" | grep -o '[0-9]*$')
check "csv has one line per leaf" bash -c "[ \$(wc -l < '$tmp/leaves.csv') -eq $leaves ]"
check "obj has 8 vertices and 6 faces per leaf" bash -c "[ \$(grep -c '^v ' '$tmp/leaves.obj') -eq $((8 * leaves)) ] && [ \$(grep -c '^f ' '$tmp/leaves.obj') -eq $((6 * leaves)) ]"
check "quiet when not a terminal" bash -c "'$bin' render --model '$bunny' --res 0.05 --size 16x12 --spp 2 --backend cpu --out '$tmp/q.png' 2>'$tmp/q.err' && ! grep -q \$'\\r' '$tmp/q.err' && ! grep -q '%' '$tmp/q.err'"
check "csv boxes are r wide on every axis" bash -c "awk -F, '{ for (k = 1; k <= 3; ++k) if ((\$(k + 3) - \$k - 0.05)^2 > 1e-18) bad = 1 } END { exit bad }' '$tmp/leaves.csv'"

# ---- reliability (issue 10) -----------------------------------------------------------------
# Hostile inputs are refused at once: every one of these within 10 s (most in milliseconds).
expect_fast_error() {  # expect_fast_error "what" "pattern" args...: expect_error within 10 s
  local t0 t1
  t0=$(date +%s%N)
  expect_error "$@"
  t1=$(date +%s%N)
  if [ $(( (t1 - t0) / 1000000 )) -gt 10000 ]; then
    fail=$((fail + 1)); echo "FAIL: $1: took $(( (t1 - t0) / 1000000 )) ms"
  fi
}
mkfifo "$tmp/pipe.obj" "$tmp/pipe.json" "$tmp/pipe.ply.gz"
ln -s /dev/zero "$tmp/zero.obj"
ln -s /dev/urandom "$tmp/random.ply"
expect_fast_error "FIFO as --model" "FIFO.*not a regular file" render --model "$tmp/pipe.obj" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "FIFO as .ply.gz" "FIFO" render --model "$tmp/pipe.ply.gz" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "FIFO as --scene" "FIFO.*scene" render --scene "$tmp/pipe.json" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "/dev/zero as x.obj" "character device.*not a regular file" render --model "$tmp/zero.obj" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "/dev/urandom as x.ply" "character device" render --model "$tmp/random.ply" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "FIFO to export-leaves" "FIFO" export-leaves --model "$tmp/pipe.obj" --res 0.1 --out "$tmp/l.csv"
# A gzip bomb made here: 200 MiB of zeros declared as vertices, about 200 KiB compressed.
ply_head() {  # ply_head FORMAT VERTICES FACES [extra header lines]
  printf 'ply\nformat %s 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\nelement face %s\nproperty list uchar int vertex_indices\n%bend_header\n' "$1" "$2" "$3" "${4:-}"
}
{ ply_head binary_little_endian 17476266 1; head -c 209715200 /dev/zero; } | gzip -1 >"$tmp/bomb.ply.gz"
expect_fast_error "gzip bomb" "100:1" render --model "$tmp/bomb.ply.gz" --out "$tmp/a.png" "${small[@]}"
# One face claiming 10^9 indices (plain, gzip with the zeros behind it, ascii).
{ ply_head binary_little_endian 3 1 | sed 's/list uchar int/list uint int/'; head -c 36 /dev/zero; printf '\x00\xca\x9a\x3b'; head -c 4000 /dev/zero; } >"$tmp/billion.ply"
{ cat "$tmp/billion.ply"; head -c 100000000 /dev/zero; } | gzip -1 >"$tmp/billion.ply.gz"
{ ply_head ascii 3 1; printf '0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2 0 1 2\n'; } >"$tmp/billion_ascii.ply"
expect_fast_error "10^9-index face" "face 0 of 1.*1000000000" render --model "$tmp/billion.ply" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "10^9-index face, gzip" "face 0 of 1.*1000000000" render --model "$tmp/billion.ply.gz" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "10^9-index face, ascii" "face 0 of 1.*1000000000" render --model "$tmp/billion_ascii.ply" --out "$tmp/a.png" "${small[@]}"
# An unused element of 10^9 values: the file cannot hold it.
{ ply_head binary_little_endian 3 1 'element junk 1000000000\nproperty uchar v\n'; head -c 36 /dev/zero; printf '\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00'; head -c 1000 /dev/zero; } >"$tmp/junk.ply"
expect_fast_error "unused element of 10^9 values" "junk.*too short" render --model "$tmp/junk.ply" --out "$tmp/a.png" "${small[@]}"
# The memory budget covers the mesh: its header's counts are refused before allocation.
{ ply_head ascii 2000000 1; } >"$tmp/counts.ply"
yes '0 0 0' | head -n 2000000 >>"$tmp/counts.ply"; echo '3 0 1 2' >>"$tmp/counts.ply"
expect_fast_error "mesh over --max-memory-mb" "mesh its header declares.*over the memory budget.*--max-memory-mb 20" render --model "$tmp/counts.ply" --max-memory-mb 20 --out "$tmp/a.png" "${small[@]}"
# ... and the octree: the message names the budget and the finest resolution that fits.
expect_fast_error "octree over --max-memory-mb" "over the octree memory budget.*--max-memory-mb 2 .*finest resolution that fits is --res [0-9.]+" render --model "$bunny" --res 0.002 --max-memory-mb 2 --out "$tmp/a.png" "${small[@]}"
finest=$(grep -oE 'fits is --res [0-9.e-]+' "$tmp/err" | grep -oE '[0-9.e-]+$')
expect_ok "the suggested resolution fits" render --model "$bunny" --res "$finest" --max-memory-mb 2 --out "$tmp/fits.png" "${small[@]}"
expect_error "bad --max-memory-mb" "max-memory-mb" render --model "$bunny" --max-memory-mb -3 --out "$tmp/a.png" "${small[@]}"
# OBJ indices that used to wrap around, a BOM, PLY format 2.0, scene values beyond float.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 4294967295\n' >"$tmp/wrap1.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 4294967299\n' >"$tmp/wrap2.obj"
expect_fast_error "OBJ index 4294967295" "face 0: vertex index.*4294967295.*out of range" render --model "$tmp/wrap1.obj" --out "$tmp/a.png" "${small[@]}"
expect_fast_error "OBJ index 4294967299" "face 0: vertex index.*4294967299.*out of range" render --model "$tmp/wrap2.obj" --out "$tmp/a.png" "${small[@]}"
{ printf '\xef\xbb\xbf'; cat "$bunny"; } >"$tmp/bom.obj"
expect_ok "BOM bunny" render --model "$tmp/bom.obj" --res 0.1 --out "$tmp/bom.png" --stats "$tmp/bom.json" "${small[@]}"
expect_ok "plain bunny" render --model "$bunny" --res 0.1 --out "$tmp/plain.png" --stats "$tmp/plain.json" "${small[@]}"
check "a BOM changes nothing (same leaves)" bash -c "[ \"\$(grep '\"leaves\"' '$tmp/bom.json')\" = \"\$(grep '\"leaves\"' '$tmp/plain.json')\" ]"
{ ply_head ascii 3 1 | sed 's/ascii 1.0/ascii 2.0/'; printf '0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'; } >"$tmp/v2.ply"
expect_fast_error "PLY format ascii 2.0" "unsupported PLY format version '2.0'" render --model "$tmp/v2.ply" --out "$tmp/a.png" "${small[@]}"
for key in '"ground": {"y": 1e39}' '"light": {"radius": 1e39}' '"sphere": {"radius": 1e39}' '"sphere": {"ior": 1e39}' '"cloud": {"alpha": -1e39}' '"camera": {"fov_y_deg": 1e39}'; do
  echo '{ "model": "'"$bunny"'", '"$key"' }' >"$tmp/big.json"
  expect_fast_error "scene $key" "out of range|float range" render --scene "$tmp/big.json" --out "$tmp/a.png" "${small[@]}"
done
expect_fast_error "newline in a model path" "no such file" render --model "$tmp/a
b.obj" --out "$tmp/a.png" "${small[@]}"
# Light cache cost: --res 0.002, 16x16, 1 spp takes seconds (shadow rays are cheaper here).
t0=$(date +%s%N)
expect_ok "res 0.002 16x16 1 spp" render --res 0.002 --size 16x16 --spp 1 --backend cpu --out "$tmp/fine.png" --stats "$tmp/fine.json"
check "res 0.002 finishes within 20 s" test $(( ($(date +%s%N) - t0) / 1000000 )) -lt 20000
check "res 0.002 uses shadow rays, said in the stats" grep -q '"light_estimator": "shadow"' "$tmp/fine.json"
echo '{ "model": "'"$bunny"'", "cloud": {"light_cache_samples": 1048576} }' >"$tmp/bigcache.json"
expect_last_error "light cache of hours on the CPU" "light cache.*8046 leaves x 1048576 samples.*shadow traversals" render --scene "$tmp/bigcache.json" --res 0.02 --light-cache on --out "$tmp/a.png" "${small[@]}"

# Outputs: atomic, and every write error is exit 1.
ln -s /dev/full "$tmp/full.png"; ln -s /dev/full "$tmp/full.pfm"; ln -s /dev/full "$tmp/full.json"; ln -s /dev/full "$tmp/full.csv"
expect_last_error "PNG to a full disk" "full.png.*No space left" render --model "$bunny" --res 0.1 --out "$tmp/full.png" "${small[@]}"
expect_last_error "PFM to a full disk" "full.pfm.*No space left" render --model "$bunny" --res 0.1 --out "$tmp/full.pfm" "${small[@]}"
expect_last_error "stats to a full disk" "full.json.*No space left" render --model "$bunny" --res 0.1 --out "$tmp/ok2.png" --stats "$tmp/full.json" "${small[@]}"
expect_last_error "export to a full disk" "full.csv.*No space left" export-leaves --model "$bunny" --res 0.1 --out "$tmp/full.csv"
expect_error "missing folder" "cannot write there" render --model "$bunny" --res 0.1 --out "$tmp/no/such/a.png" "${small[@]}"
expect_error "stats into a missing folder" "cannot write there" render --model "$bunny" --res 0.1 --out "$tmp/a.png" --stats "$tmp/no/s.json" "${small[@]}"
rm -f "$tmp/fresh.png"
expect_error "failed render" "no such file" render --model "$tmp/nope.obj" --out "$tmp/fresh.png" "${small[@]}"
check "no empty file left by a failed render" test ! -e "$tmp/fresh.png"
echo OLD >"$tmp/old.png"
expect_error "failed render over an old file" "no such file" render --model "$tmp/nope.obj" --out "$tmp/old.png" "${small[@]}"
check "the old file survives a failure" grep -qx OLD "$tmp/old.png"
check "no temporary files left" bash -c "! ls -a '$tmp' | grep -q '\.tmp-'"
# A write that fails midway (the file-size limit stands in for a full disk): exit 1, the old
# file intact, no temporary file left.
for ext in png pfm; do
  echo OLD >"$tmp/old2.$ext"
  bash -c "trap '' XFSZ; ulimit -f 1; exec '$bin' render --model '$bunny' --res 0.1 --size 64x48 --spp 1 --backend cpu --out '$tmp/old2.$ext'" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  check "$ext write failing midway: exit 1" test "$rc" -eq 1
  check "$ext write failing midway: one clear line" grep -q "^octocloud: .*old2.$ext: write failed: File too large" "$tmp/err"
  check "$ext write failing midway: the old file survives" grep -qx OLD "$tmp/old2.$ext"
done
check "no temporary files left after failed writes" bash -c "! ls -a '$tmp' | grep -q '\.tmp-'"
if [ "$(id -u)" -ne 0 ]; then
  mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
  expect_error "read-only folder" "cannot write there" render --model "$bunny" --res 0.1 --out "$tmp/ro/a.png" "${small[@]}"
fi

# Interrupts: the first SIGINT (or SIGTERM) keeps the accumulation, exit 130; a second is at once.
interrupt_test() {  # interrupt_test SIGNAL COUNT
  local sig=$1 count=$2 out="$tmp/int-$1-$2.png" st="$tmp/int-$1-$2.json" log="$tmp/int-$1-$2.err" pid rc k
  rm -f "$out" "$st"
  "$bin" render --model "$bunny" --res 0.05 --size 64x48 --spp 10000000 --backend cpu --out "$out" --stats "$st" 2>"$log" &
  pid=$!
  for k in $(seq 100); do grep -q '^backend' "$log" 2>/dev/null && break; sleep 0.1; done
  sleep 0.5
  for k in $(seq "$count"); do kill "-$sig" "$pid"; done
  wait "$pid"; rc=$?
  check "$sig x$count: exit 130" test "$rc" -eq 130
  if [ "$count" -eq 1 ]; then
    check "$sig: the image is written" test -s "$out"
    check "$sig: stats say interrupted" grep -q '"interrupted": true' "$st"
    local spp
    spp=$(grep -o '^  "spp": [0-9]*' "$st" | grep -o '[0-9]*$')
    check "$sig: stats carry the spp reached ($spp)" test "${spp:-0}" -gt 0 -a "${spp:-0}" -lt 10000000
    check "$sig: stderr says the spp" grep -q "interrupted at $spp of 10000000 spp" "$log"
  fi
}
interrupt_test INT 1
interrupt_test TERM 1
interrupt_test INT 2
# Checkpoints: written during the render, the final image at the end.
expect_ok "checkpoint" render --model "$bunny" --res 0.05 --size 64x48 --spp 400 --backend cpu --checkpoint 0.2 --out "$tmp/cp.png" --stats "$tmp/cp.json"
check "checkpoints were written" grep -q '^checkpoint: [0-9]* spp written' "$tmp/err"
check "final stats not a checkpoint" grep -q '"checkpoint": false' "$tmp/cp.json"
expect_error "bad checkpoint" "checkpoint" render --model "$bunny" --checkpoint 0 --out "$tmp/a.png" "${small[@]}"

# Installed: cmake --install to a temporary prefix, run from elsewhere without the checkout.
builddir=$(dirname "$bin")
if [ -f "$builddir/cmake_install.cmake" ] && cmake --install "$builddir" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1; then
  check "installed binary" test -x "$tmp/prefix/bin/octocloud"
  check "installed assets" test -f "$tmp/prefix/share/octocloud/assets/scenes/bunny.json"
  check "installed binary renders the default scene from any folder" bash -c "cd / && env -u OCTOCLOUD_ASSETS '$tmp/prefix/bin/octocloud' render --out '$tmp/inst.png' --size 16x12 --spp 1 --backend cpu 2>/dev/null && test -s '$tmp/inst.png'"
  mkdir -p "$tmp/lonely" && cp "$bin" "$tmp/lonely/octocloud"
  check "a copied binary renders --model without a scene file" bash -c "cd / && env -u OCTOCLOUD_ASSETS '$tmp/lonely/octocloud' render --model '$(realpath "$bunny")' --out '$tmp/lonely.png' --size 16x12 --spp 1 --backend cpu 2>/dev/null"
  check "a copied binary without assets says where it looked" bash -c "cd / && env -u OCTOCLOUD_ASSETS '$tmp/lonely/octocloud' render --out '$tmp/l2.png' --size 16x12 --spp 1 --backend cpu 2>&1 | grep -q 'bundled bunny was not found'"
else
  fail=$((fail + 1)); echo "FAIL: cmake --install: $(tail -3 "$tmp/install.log")"
fi

# .exr: written where the build has OpenEXR (--version says so), else refused in one line.
if "$bin" --version | grep -q "openexr: yes"; then
  expect_ok ".exr output" render --model "$bunny" --out "$tmp/x.exr" "${small[@]}"
  check ".exr written" test -s "$tmp/x.exr"
else
  expect_error ".exr without OpenEXR" "no OpenEXR" render --model "$bunny" --out "$tmp/x.exr" "${small[@]}"
fi
# --res is a decimal number; other text is refused naming the flag.
expect_error "resolution not a number" "--res expects a number" render --model "$bunny" --res 0.02x --out "$tmp/a.png" "${small[@]}"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
