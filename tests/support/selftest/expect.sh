#!/usr/bin/env bash
# expect.sh STATUS PATTERN COMMAND…: runs COMMAND and passes when it exits with STATUS and its
# output (stdout and stderr) matches the extended regular expression PATTERN.
set -u
want=$1 pattern=$2
shift 2
out=$("$@" 2>&1)
status=$?
if [ "$status" -ne "$want" ]; then
  printf '%s\nexpected exit status %s, got %s\n' "$out" "$want" "$status"
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$out"; then
  printf '%s\nthe output does not match: %s\n' "$out" "$pattern"
  exit 1
fi
