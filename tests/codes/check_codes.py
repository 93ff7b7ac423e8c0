#!/usr/bin/python3
"""Every diagnostic code of docs/diagnostics.md is emitted by the test suite, and every code the
suite emits is documented there.

    check_codes.py LOG SOURCE_DIR TEST_BINARY…

LOG is the file that ETHOS_CODE_LOG named for the whole ctest run (grammar/code_log.hpp): a code a
line for each diagnostic, case-file problem, command-line error and lint finding that ethos
emitted, and `ran:NAME` for each doctest case run (tests/support/doctest_main.hpp). ctest runs
this after every other test (a fixture's cleanup, tests/CMakeLists.txt). Only a run of the whole
suite can say that a code is never emitted: when some doctest case of the TEST_BINARYs did not
run (`ctest -R …`), this exits 77, which ctest reports as skipped.
"""
import re
import subprocess
import sys

log_file, root, binaries = sys.argv[1], sys.argv[2], sys.argv[3:]

try:
    lines = open(log_file, encoding="utf-8").read().splitlines()
except FileNotFoundError:
    lines = []
emitted = {}
ran = set()
for line in lines:
    if line.startswith("ran:"):
        ran.add(line[4:])
    elif re.fullmatch(r"[EWL]\d{3,4}", line):
        emitted[line] = emitted.get(line, 0) + 1

cases = set()
for binary in binaries:
    listing = subprocess.run([binary, "--list-test-cases", "--no-version"], capture_output=True, text=True, check=True).stdout
    for line in listing.splitlines():
        if line and not line.startswith("[doctest]") and not line.startswith("====="):
            cases.add(line)
if not cases:
    print("check_codes: the test binaries list no test case")
    sys.exit(1)
if not cases <= ran:
    print(f"skipped: a partial run ({len(cases & ran)} of {len(cases)} doctest cases ran): "
          "the emitted codes are checked after a run of the whole suite")
    sys.exit(77)

documented = set()
for line in open(f"{root}/docs/diagnostics.md", encoding="utf-8"):
    m = re.match(r"\| ([EWL]\d{3,4}) \|", line)
    if m:
        documented.add(m.group(1))

failures = []
for code in sorted(documented - emitted.keys()):
    failures.append(f"{code} is documented in docs/diagnostics.md, but no test made ethos emit it")
for code in sorted(emitted.keys() - documented):
    failures.append(f"{code} was emitted {emitted[code]} times, but docs/diagnostics.md does not document it")
for f in failures:
    print("FAIL", f)
print(f"check_codes: {len(documented)} documented codes; {len(emitted)} emitted by the suite, "
      f"{sum(emitted.values())} times in all, over {len(ran)} doctest cases and the other tests")
sys.exit(1 if failures else 0)
