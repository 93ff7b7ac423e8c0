#!/usr/bin/env bash
# The manual pages (cli/manual.hpp) in DIR: one for ethos and one for each command ETHOS has, each
# read by groff without a warning (-ww), and each listing what `ethos COMMAND --help` lists.
#
#   tests/install/man_pages.sh DIR ETHOS
set -euo pipefail
dir=$1 ethos=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v groff > /dev/null || fail "groff is not installed (tools/install-deps installs groff-base)"
# Every command, as an unknown one lists them: "the commands are check, init, … and sweep".
mapfile -t commands < <("$ethos" no-such-command 2>&1 | sed -n 's/.*; the commands are //p' | sed 's/ and /, /' | tr ',' '\n' | tr -d ' ')
[ "${#commands[@]}" -ge 12 ] || fail "ethos lists only ${#commands[@]} commands"
for page in ethos "${commands[@]/#/ethos-}"; do
  f="$dir/$page.1"
  [ -f "$f" ] || fail "there is no manual page $page(1) in $dir"
  warnings=$(groff -man -ww -z "$f" 2>&1) || fail "groff cannot read $page(1)"
  [ -z "$warnings" ] || { echo "$warnings" >&2; fail "groff warns about $page(1)"; }
done
for c in "${commands[@]}"; do   # every flag of the command's --help is on its page
  for flag in $("$ethos" "$c" --help | grep -o -e '--[a-z][a-z-]*' | sort -u); do
    grep -q -F -e "$(printf '%s' "${flag}" | sed 's/-/\\-/g')" "$dir/ethos-$c.1" || fail "ethos-$c(1) does not list $flag"
  done
done
grep -q -F 'ethos\-table' "$dir/ethos.1" || fail "ethos(1) does not name ethos-table(1)"
echo "ok: ${#commands[@]} commands, $((${#commands[@]} + 1)) pages"
