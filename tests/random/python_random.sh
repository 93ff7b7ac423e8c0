#!/bin/sh
# tests/random/python_random.py under Debian's python3; without it the test is skipped (77), never passed.
[ -x /usr/bin/python3 ] || { echo "SKIPPED: no /usr/bin/python3 to compare with"; exit 77; }
exec /usr/bin/python3 "$(dirname "$0")/python_random.py" "$@"
