#!/usr/bin/env bash
# Runs one libFuzzer target for a fixed time from its seeds (tests/fuzz/seeds/<target>, plus the
# matching bundled assets), after replaying every input that ever failed it
# (tests/fuzz/regressions/<target>). Prints executions and findings; exit 1 on a finding.
#   scripts/fuzz.sh obj|ply|ply_gz|scene|part SECONDS [BUILD_DIR (default build-asan)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
target=${1:?target}; seconds=${2:?seconds}; build=${3:-build-asan}
bin="$root/$build/tests/fuzz/fuzz_$target"
[ -x "$bin" ] || bin="$build/tests/fuzz/fuzz_$target"
[ -x "$bin" ] || { echo "fuzz.sh: $bin not built (scripts/sanitize.sh asan builds it)" >&2; exit 1; }
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
cp "$root/tests/fuzz/seeds/$target/"* "$corpus/"
case "$target" in
  obj) cp "$root/assets/bunny.obj" "$corpus/" ;;
  scene) cp "$root/assets/scenes/"*.json "$corpus/" ;;
esac
artifacts="$root/$build/fuzz-artifacts/$target"
mkdir -p "$artifacts"
regressions=("$root/tests/fuzz/regressions/$target/"*)
files=()
for f in "${regressions[@]}"; do [ -f "$f" ] && files+=("$f"); done
if [ ${#files[@]} -gt 0 ]; then
  "$bin" -rss_limit_mb=2048 -timeout=10 "${files[@]}" >/dev/null 2>&1 || { echo "fuzz $target: a regression input fails again" >&2; exit 1; }
fi
log="$artifacts/run-$(date -u +%Y%m%d-%H%M%S)-$$.log"  # one log per run (runs may overlap)
stamp="$artifacts/.start-$$"
: >"$stamp"
set +e
"$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1
rc=$?
set -e
execs=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
crashes=$(find "$artifacts" -maxdepth 1 -type f -newer "$stamp" \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
rm -f "$stamp"
echo "fuzz $target: ${seconds} s, $execs executions, rc $rc, $crashes new finding(s) in $artifacts (log $log)"
if [ $rc -ne 0 ]; then
  tail -40 "$log" >&2
  exit 1
fi
