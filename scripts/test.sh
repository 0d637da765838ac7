#!/usr/bin/env bash
# Sets up and builds octocloud (as scripts/run.sh does), then runs the whole test suite with
# ctest: unit tests, command-line tests, and the viewer tests under Xvfb. Then the reliability
# checks (scripts/sanitize.sh): the unit and command-line tests under AddressSanitizer +
# UndefinedBehaviorSanitizer, each fuzz target for FUZZ_SECONDS (default 15), and the viewer's
# background builder and the CPU renderer under ThreadSanitizer. OC_SKIP_SANITIZERS=1 skips
# them. GPU tests run on a GPU machine with scripts/device/gpu-check.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" release
"$root/scripts/check-format.sh"
status=0
ctest --preset release "$@" || status=$?
# ctest names skipped tests but not why: each prints a "SKIPPED: reason" line.
log="$root/build/Testing/Temporary/LastTest.log"
[ -f "$log" ] && awk '/^"[^"]+" start time/ {name = $1} /^SKIPPED: / {print "skipped " name ": " substr($0, 10)}' "$log"
[ "$status" -eq 0 ] || exit "$status"
if [ "${OC_SKIP_SANITIZERS:-0}" != 1 ]; then
  "$root/scripts/sanitize.sh" asan
  "$root/scripts/sanitize.sh" tsan
fi
