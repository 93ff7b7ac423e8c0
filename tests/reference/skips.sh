#!/usr/bin/env bash
# tests/reference/skips.sh BUILD [with|without]: runs BUILD's whole suite through ctest and checks
# what it skipped.
#   without (the default): with ETHOS_REFERENCE pointed at a folder that does not exist, as on a
#           user's machine. Every test passes or skips, and the skipped ones are exactly those of
#           tests/needs-reference.txt (a test that skips unlisted, or a listed one that runs, fails).
#   with:   with the reference where ETHOS_REFERENCE (or its default) says. Nothing skips.
# ctest's own failures (a failing test, a vacuous one: tests/support/doctest_main.hpp) fail it too.
set -uo pipefail
build=${1:?usage: tests/reference/skips.sh BUILD [with|without]}
mode=${2:-without}
root=$(cd "$(dirname "$0")/../.." && pwd)
log=$(mktemp)
trap 'rm -f "$log" "$log.skipped" "$log.listed"' EXIT
case $mode in
  without) ETHOS_REFERENCE=$(mktemp -u -d)/no-reference ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" > "$log" 2>&1 ;;
  with) ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" > "$log" 2>&1 ;;
  *) echo "skips.sh: unknown mode $mode; use with or without" >&2; exit 2 ;;
esac
status=$?
# ctest's line for a skipped test: " 17/286 Test  #18: NAME .....***Skipped   0.00 sec"
sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \(.*[^.]\) \.*\*\*\*Skipped.*/\1/p' "$log" | LC_ALL=C sort -u > "$log.skipped"
if [ "$mode" = without ]; then
  grep -v '^#' "$root/tests/needs-reference.txt" | grep -v '^$' | LC_ALL=C sort -u > "$log.listed"
else
  : > "$log.listed"
fi
tail -n 3 "$log"
if [ $status -ne 0 ]; then
  cat "$log"
  echo "skips.sh: the suite failed ($mode the reference)"
  exit 1
fi
if ! cmp -s "$log.skipped" "$log.listed"; then
  echo "skips.sh: the tests skipped $mode the reference are not those of tests/needs-reference.txt:"
  diff "$log.listed" "$log.skipped" | sed -n 's/^< /  listed, but ran:   /p; s/^> /  skipped, unlisted: /p'
  exit 1
fi
if [ "$mode" = without ]; then
  echo "skips.sh: $(wc -l < "$log.skipped") tests skipped without the reference, as tests/needs-reference.txt says"
else
  echo "skips.sh: no test skipped with the reference"
fi
