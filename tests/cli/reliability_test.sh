#!/usr/bin/env bash
# The input and output layers through the real binary (RELIABILITY.md): `merge` against corrupt,
# blocking, endless and lying part descriptions (with its peak memory measured), its memory
# budget; outputs that keep what the user had (links, modes, read-only files, long names);
# temporaries removed on SIGINT and after a SIGKILL; all of a command's outputs or none.
#   reliability_test.sh OCTOCLOUD ASSET_DIR
set -u
bin=$(realpath "$1")  # absolute: the test runs in its own folder
assets=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() {
  fail=$((fail + 1))
  echo "FAIL: $*"
}
small=(--model "$assets/bunny.obj" --res 0.05 --size 64x24 --spp 2 --backend cpu)
# expect_error WHAT PATTERN CMD...: exit 1, one line on stderr matching PATTERN, within 20 s.
expect_error() {
  local what=$1 pattern=$2
  shift 2
  timeout 20 "$@" >out.txt 2>err.txt
  local rc=$?
  if [ $rc -eq 1 ] && [ "$(grep -c . err.txt)" -eq 1 ] && grep -qiE -- "$pattern" err.txt; then ok; else bad "$what: exit $rc, $(head -c 400 err.txt)"; fi
}
# peak_kb CMD...: runs CMD (its output to out.txt and err.txt), prints its peak resident memory
# in KiB (getrusage of the waited child: exact, not sampled).
peak_kb() {
  python3 -c 'import resource, subprocess, sys
with open("out.txt", "w") as o, open("err.txt", "w") as e:
    subprocess.run(sys.argv[1:], stdout=o, stderr=e)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$@"
}
# Under AddressSanitizer (scripts/sanitize.sh) the shadow memory and the quarantine of freed
# blocks add tens of MiB that are not the program's: there only the refusals are checked.
sanitized=0
grep -aq __asan_init "$bin" && sanitized=1
[ $sanitized -eq 1 ] && echo "AddressSanitizer build: the peaks are printed, not bounded"
set_json() {  # set_json FILE KEY VALUE...: rewrites keys of a JSON object (values as JSON)
  python3 - "$@" <<'EOF'
import json, sys
path = sys.argv[1]
j = json.load(open(path))
for k, v in zip(sys.argv[2::2], sys.argv[3::2]):
    j[k] = json.loads(v)
json.dump(j, open(path, "w"))
EOF
}

"$bin" render "${small[@]}" --tile 0/2 --out t0.pfm >/dev/null 2>&1 || bad "tile 0"
"$bin" render "${small[@]}" --tile 1/2 --out t1.pfm >/dev/null 2>&1 || bad "tile 1"
cp t1.pfm.json t1.good.json

# 1. Counts that overflow int: refused by range, no crash.
set_json t1.pfm.json row_begin 1 rows 2147483647
expect_error "rows overflowing int (--partial)" "'rows' is 2147483647, outside" "$bin" merge --partial --out m.pfm t1.pfm
expect_error "rows overflowing int" "'rows' is 2147483647, outside" "$bin" merge --out m.pfm t0.pfm t1.pfm
cp t1.good.json t1.pfm.json
set_json t1.pfm.json rows 20000000000
expect_error "rows beyond 64-bit int" "'rows' is 20000000000, outside" "$bin" merge --partial --out m.pfm t1.pfm
cp t1.good.json t1.pfm.json
set_json t1.pfm.json row_begin 20 rows 10
expect_error "a band past the image" "inconsistent sizes" "$bin" merge --partial --out m.pfm t1.pfm
cp t1.good.json t1.pfm.json

# 2. Blocking and endless inputs: refused at once.
mkfifo p.pfm
cp t1.good.json p.pfm.json
expect_error "a FIFO as the part" "FIFO" "$bin" merge --partial --out m.pfm p.pfm
cp t1.pfm z.pfm
ln -s /dev/zero z.pfm.json
expect_error "the description linked to /dev/zero" "character device" "$bin" merge --partial --out m.pfm z.pfm
cp t1.pfm q.pfm
mkfifo q.pfm.json
expect_error "a FIFO as the description" "FIFO" "$bin" merge --partial --out m.pfm q.pfm

# 3. A description that claims a huge image: refused from the headers, before any allocation.
cp t1.pfm big.pfm
cp t1.good.json big.pfm.json
set_json big.pfm.json width 16384 height 16384 row_begin 0 rows 16384 tile '[0, 1]'
t0=$(date +%s%N)
peak=$(peak_kb "$bin" merge --partial --out m.pfm big.pfm)
ms=$((($(date +%s%N) - t0) / 1000000))
grep -q "is 64x12, its description says 16384x16384" err.txt && ok || bad "lying description: $(cat err.txt)"
echo "a 64x12 part claiming 16384x16384: refused in $ms ms, peak $peak KiB"
{ [ "$peak" -lt 65536 ] || [ $sanitized -eq 1 ]; } && [ "$ms" -lt 5000 ] && ok || bad "lying description took $ms ms and $peak KiB"

# merge's memory budget names what would fit.
expect_error "merge over its budget" "over the memory budget of .*--max-memory-mb 1 would fit" \
  "$bin" merge --max-memory-mb 0.01 --out m.pfm t0.pfm t1.pfm
expect_error "merge with a bad budget" "max-memory-mb must be a positive" "$bin" merge --max-memory-mb -3 --out m.pfm t0.pfm t1.pfm
"$bin" merge --out m.pfm t0.pfm t1.pfm >/dev/null 2>&1 && [ -s m.pfm ] && [ -s m.pfm.json ] && ok || bad "the good merge"

# 5. Long names: 250 bytes write; 260 are refused before any work.
long=$(printf 'n%.0s' $(seq 1 246)).pfm
"$bin" render "${small[@]}" --out "$long" >/dev/null 2>err.txt && [ -s "$long" ] && ok || bad "a 250-byte name: $(cat err.txt)"
toolong=$(printf 'n%.0s' $(seq 1 256)).pfm
t0=$(date +%s%N)
expect_error "a 260-byte name" "file name is 260 bytes, longer than the 255" "$bin" render --model "$assets/bunny.obj" \
  --res 0.004 --fill solid --size 640x480 --spp 64 --out "$toolong"
[ $((($(date +%s%N) - t0) / 1000000)) -lt 3000 ] && ok || bad "the long name was refused only after the work"

# 6. What the user had: a read-only file is refused up front; a link writes its target; hard
# links are refused; the mode stays.
echo keep >ro.pfm
chmod 444 ro.pfm
expect_error "a read-only target" "is read-only \(mode 0444\)" "$bin" render "${small[@]}" --out ro.pfm
[ "$(cat ro.pfm)" = keep ] && ok || bad "the read-only file changed"
echo old >real.pfm
ln -s real.pfm link.pfm
"$bin" render "${small[@]}" --out link.pfm >/dev/null 2>&1 || bad "render through a link"
[ -L link.pfm ] && [ "$(head -c 2 real.pfm)" = PF ] && ok || bad "the link was replaced or its target not written"
ln -s missing-target.pfm dangling.pfm
"$bin" render "${small[@]}" --out dangling.pfm >/dev/null 2>&1 && [ -L dangling.pfm ] && [ -s missing-target.pfm ] && ok ||
  bad "a dangling link was not completed"
echo h >h1.pfm
ln h1.pfm h2.pfm
expect_error "a target with another hard link" "has 2 hard links" "$bin" render "${small[@]}" --out h1.pfm
echo x >m640.pfm
chmod 640 m640.pfm
"$bin" render "${small[@]}" --out m640.pfm >/dev/null 2>&1
[ "$(stat -c %a m640.pfm)" = 640 ] && [ "$(head -c 2 m640.pfm)" = PF ] && ok || bad "the mode was not kept: $(stat -c %a m640.pfm)"

# The owner stays where the process may keep it (root: a file of another user stays theirs).
if [ "$(id -u)" -eq 0 ] && id nobody >/dev/null 2>&1; then
  echo x >theirs.pfm
  chown nobody theirs.pfm
  "$bin" render "${small[@]}" --out theirs.pfm >/dev/null 2>&1
  [ "$(stat -c %U theirs.pfm)" = nobody ] && [ "$(head -c 2 theirs.pfm)" = PF ] && ok || bad "the owner was not kept: $(stat -c %U theirs.pfm)"
fi

# 9. All outputs or none: a stats write that fails leaves no new image.
if [ -w /dev/full ]; then
  "$bin" render "${small[@]}" --out new.pfm --stats /dev/full >out.txt 2>err.txt
  rc=$?
  [ $rc -eq 1 ] && grep -q "/dev/full: write failed" err.txt && ok || bad "stats to a full device: exit $rc, $(tail -n 1 err.txt)"
  [ ! -e new.pfm ] && ok || bad "the image was committed although the stats failed"
fi

# 4. Temporaries: SIGINT during export-leaves and merge removes them; a SIGKILL's is named and
# removed by the next write to the same target.
"$bin" export-leaves --model "$assets/bunny.obj" --res 0.0012 --out big.csv 2>err.txt &
pid=$!
for _ in $(seq 1 100); do ls -A | grep -q '^\.oc-.*\.tmp$' && break; sleep 0.05; done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 130 ] && ! ls -A | grep -q '\.tmp$' && [ ! -e big.csv ] && ok || bad "SIGINT during export-leaves: exit $rc, left $(ls -A | grep tmp)"
"$bin" export-leaves --model "$assets/bunny.obj" --res 0.0012 --out big.csv 2>err.txt &
pid=$!
for _ in $(seq 1 100); do ls -A | grep -q '^\.oc-.*\.tmp$' && break; sleep 0.05; done
kill -KILL $pid
wait $pid 2>/dev/null
ls -A | grep -q '^\.oc-.*\.tmp$' && ok || bad "no temporary to find after SIGKILL (the test is void)"
"$bin" export-leaves --model "$assets/bunny.obj" --res 0.05 --out big.csv 2>err.txt >/dev/null
grep -q "removed .*\.oc-.*\.tmp .*a temporary file an earlier run that was stopped left for big.csv" err.txt && ! ls -A | grep -q '\.tmp$' &&
  ok || bad "the stale temporary was not removed and named: $(cat err.txt); $(ls -A | grep tmp)"

# 7. --max-memory-mb bounds the peak: a mesh grows only within the budget (capacity and the copy
# while an array grows counted, a vertex at 36 bytes with the build's normalised copy); the
# peak stays within 10% of the budget plus 48 MiB (the binary, its libraries and the readers'
# buffers; a refusal at once peaks at about 9 MiB).
within() {  # within PEAK_KB BUDGET_MB
  [ $sanitized -eq 1 ] || [ "$1" -le $(($2 * 1024 * 11 / 10 + 48 * 1024)) ]
}
# An OBJ of 2.5 M vertices (no counts to check first: it grows as read) at a budget of 64 MiB.
awk 'BEGIN { for (i = 0; i < 2500000; ++i) printf "v %d %d %d\n", i % 1000, int(i / 1000) % 1000, int(i / 1000000); print "f 1 2 3" }' >grow.obj
peak=$(peak_kb "$bin" export-leaves --model grow.obj --res 0.1 --max-memory-mb 64 --out g.csv)
echo "a growing OBJ of 2.5 M vertices at --max-memory-mb 64: peak $((peak / 1024)) MiB, $(tail -n 1 err.txt)"
grep -q "memory budget" err.txt && within "$peak" 64 && ok || bad "growing OBJ: peak $peak KiB, $(tail -n 1 err.txt)"
peak=$(peak_kb "$bin" export-leaves --model grow.obj --res 0.1 --max-memory-mb 400 --out g.csv)
echo "the same at --max-memory-mb 400: peak $((peak / 1024)) MiB, $(tail -n 1 err.txt)"
[ -s g.csv ] && within "$peak" 400 && ok || bad "growing OBJ at 400: peak $peak KiB, $(tail -n 1 err.txt)"
# One face of 3 M indices fanned into triangles (no count of them up front) at 32 MiB.
python3 - <<'EOF'
import struct
n = 3_000_001  # odd: the first index, then pairs
with open("fan.ply", "wb") as o:
    o.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            b"property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n")
    o.write(struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0))
    o.write(struct.pack("<i", n) + struct.pack("<i", 0) + struct.pack("<2i", 1, 2) * ((n - 1) // 2))
EOF
peak=$(peak_kb "$bin" export-leaves --model fan.ply --res 0.1 --max-memory-mb 32 --out f.csv)
echo "a face of 3 M indices at --max-memory-mb 32: peak $((peak / 1024)) MiB, $(tail -n 1 err.txt)"
grep -q "memory budget" err.txt && within "$peak" 32 && ok || bad "fan face: peak $peak KiB, $(tail -n 1 err.txt)"
# A compressed PLY of 2 M vertices (the issue's case in small: its counts are only known good
# once read): accepted within its budget, refused by the header check under it.
python3 - <<'EOF'
import array, gzip
n = 2_000_000
head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" % n).encode()
a = array.array("f", [0.0]) * (3 * n)
for i in range(0, n, 1):
    a[3 * i] = (i % 1000) * 0.001
    a[3 * i + 1] = ((i // 1000) % 1000) * 0.001
a[3 * n - 1] = 1.0
face = bytes([3]) + array.array("i", [0, 1, 1000]).tobytes()
with gzip.open("many.ply.gz", "wb", compresslevel=6) as o:
    o.write(head + a.tobytes() + face)
EOF
peak=$(peak_kb "$bin" export-leaves --model many.ply.gz --res 0.5 --max-memory-mb 120 --out gz.csv)
echo "a 2 M-vertex .ply.gz at --max-memory-mb 120: peak $((peak / 1024)) MiB, $(tail -n 1 err.txt)"
[ -s gz.csv ] && within "$peak" 120 && ok || bad "the .ply.gz at 120: peak $peak KiB, $(tail -n 1 err.txt)"
peak=$(peak_kb "$bin" export-leaves --model many.ply.gz --res 0.5 --max-memory-mb 48 --out gz2.csv)
echo "the same at --max-memory-mb 48: peak $((peak / 1024)) MiB, $(tail -n 1 err.txt)"
grep -q "the mesh alone needs --max-memory-mb 69" err.txt && within "$peak" 48 && ok || bad "the .ply.gz at 48: peak $peak KiB, $(tail -n 1 err.txt)"
rm -f many.ply.gz

# A 191-byte header declaring 10^9 vertices over a sparse 12 GiB file: refused at once.
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n' >sparse.ply
truncate -s 12G sparse.ply
t0=$(date +%s%N)
expect_error "10^9 vertices over a sparse file" "over the memory budget|more than the read budget" "$bin" export-leaves --model sparse.ply --res 0.1 --max-memory-mb 8000 --out s.csv
[ $((($(date +%s%N) - t0) / 1000000)) -lt 2000 ] && ok || bad "the sparse file was read"
rm -f sparse.ply grow.obj fan.ply

# 10. Scene files: duplicate keys and physically meaningless values are refused by name.
printf '{"spp": 4, "spp": 8}' >dup.json
expect_error "a duplicate key" "key 'spp' is given twice" "$bin" render --scene dup.json "${small[@]}" --out x.png
printf '{"cloud": {"alpha": 0.3, "alpha": 0.4}}' >dup2.json
expect_error "a duplicate nested key" "key 'cloud.alpha' is given twice" "$bin" render --scene dup2.json "${small[@]}" --out x.png
printf '{"light": {"intensity": [1, -2, 1]}}' >neg.json
expect_error "a negative light" "light.intensity must be finite and >= 0" "$bin" render --scene neg.json "${small[@]}" --out x.png
printf '{"ground": {"albedo": [0.5, 1.5, 0.5]}}' >alb.json
expect_error "a ground albedo over 1" "ground.albedo must be in \[0, 1\]" "$bin" render --scene alb.json "${small[@]}" --out x.png
printf '{"cloud": {"albedo": [0.5, -0.1, 0.5]}}' >calb.json
expect_error "a negative cloud albedo" "cloud.albedo must be in \[0, 1\]" "$bin" render --scene calb.json "${small[@]}" --out x.png

# 10. Messages that say what happened.
expect_error "a huge --spp quoted as given" "got 9223372036854775808" "$bin" render --model "$assets/bunny.obj" --spp 9223372036854775808 --out x.png
printf '\xef\xbb\xbf\xef\xbb\xbfv -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n' >bom2.obj
"$bin" export-leaves --model bom2.obj --res 0.1 --out bom2.csv >/dev/null 2>err.txt && ok || bad "a doubled UTF-8 BOM: $(cat err.txt)"
printf '\xff\xfev\x00 \x000\x00\n\x00' >utf16.obj
expect_error "a UTF-16 OBJ" "is UTF-16 text" "$bin" export-leaves --model utf16.obj --res 0.1 --out u.csv
printf 'v 0 0 0\n\xc3\xa9v 1 0 0\nv 0 1 0\nf 1 2 3\n' >enc.obj
expect_error "a line starting with a non-ASCII byte" "line 2: not an OBJ statement" "$bin" export-leaves --model enc.obj --res 0.1 --out u.csv
ln -s /proc/self/cmdline proc.ply
expect_error "a .ply whose size reads as 0" "more data than its size of 0 bytes" "$bin" render --model proc.ply --out x.png
mkdir -p frames-parent
expect_error "a turntable of a missing model" "no such file" "$bin" render --model nope.obj --turntable 3 --out frames-parent/new/%03d.png
[ ! -e frames-parent/new ] && ok || bad "a failed turntable left its frames' folder"

# A write that fails through a link to /dev/full says why (the stream keeps the first write's
# reason; fprintf's callers could not).
if [ -w /dev/full ]; then
  ln -s /dev/full full.obj
  expect_error "--boundary to a full device" "full.obj: write failed: No space left on device" \
    "$bin" export-leaves --model "$assets/bunny.obj" --res 0.05 --boundary --out full.obj
fi

# 8. SIGINT during a long light-cache build stops it at once (nothing rendered, nothing written).
"$bin" render --model "$assets/bunny.obj" --res 0.002 --light-cache on --spp 1 --size 16x16 --backend cpu \
  --out lc.png --stats lc.json >/dev/null 2>err.txt &
pid=$!
for _ in $(seq 1 200); do grep -q "^light:" err.txt && break; sleep 0.05; done
sleep 0.5
t0=$(date +%s%N)
kill -INT $pid
wait $pid
rc=$?
ms=$((($(date +%s%N) - t0) / 1000000))
echo "SIGINT during the light cache: exit $rc after $ms ms"
[ $rc -eq 130 ] && [ $ms -lt 2000 ] && [ ! -e lc.png ] && [ ! -e lc.json ] && ok || bad "SIGINT during the light cache: exit $rc after $ms ms"

echo "reliability: $pass passed, $fail failed"
[ $fail -eq 0 ]
