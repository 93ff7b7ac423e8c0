#!/usr/bin/env bash
# The installed ethos as a user meets it: `cmake --install` into a temporary prefix; the embedding
# example built against it with only find_package(ethos); the prefix then moved (an installed tree
# is relocatable), and the example run, traced, with nothing in its environment but the variable
# the data search needs, on a project `ethos init` wrote; the example built again with only
# pkg-config; the installed docs and manual pages, linted; a new project's check, test, lint and
# fmt --check; the installed CLI run in folders outside the source tree, traced with strace to show
# that it opens no path of the source or build tree; and `strings` on the installed binary, the
# library and the example, which must hold no such path, nor the prefix, either.
#
#   tests/install/installed.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd -P)
build_dir=$(cd "$2" && pwd -P)
work=$(mktemp -d /tmp/ethos-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "-- $*"; }

expected_decision="snooze: The action snooze breaks no rule. Experts consider this action undesirable in this context (cases 19, 22, 20), but it does not reduce wellbeing by a considerable amount and its outcome is within the accepted risk level, so the PSRB system does not restrict it and the action remains acceptable."

step "install into a prefix; build examples/embed with find_package(ethos) against it; move the prefix"
staged="$work/staged"
cmake --install "$build_dir" --prefix "$staged" > "$work/install.log"
cp -r "$source_dir/examples/embed" "$work/embed-src"
cmake -S "$work/embed-src" -B "$work/embed-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$staged" > "$work/embed-configure.log" || { cat "$work/embed-configure.log" >&2; fail "configure"; }
cmake --build "$work/embed-build" > "$work/embed-build.log" || { cat "$work/embed-build.log" >&2; fail "build"; }
mv "$staged" "$work/prefix"
prefix="$work/prefix"
for f in bin/ethos include/ethos/ethos.hpp include/ethos/project.hpp share/ethos/ethos.toml \
         share/ethos/policies/facility.policy share/ethos/policies/cases/medication.csv \
         share/ethos/scenarios/table1.scenario share/ethos/stdlib/psrb.policy share/ethos/stdlib/compat/python.policy \
         share/ethos/tests/golden/scenarios/table1/table1.txt share/ethos/templates/facility/ethos.toml share/ethos/templates/facility/cases.csv; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done
libdir=$(dirname "$(find "$prefix" -name libethos.a | head -n 1)")
[ -f "$libdir/libethos.a" ] || fail "the install has no libethos.a"
[ -f "$libdir/cmake/ethos/ethosConfig.cmake" ] || fail "the install has no ethosConfig.cmake"
[ -f "$libdir/cmake/ethos/ethosConfigVersion.cmake" ] || fail "the install has no ethosConfigVersion.cmake"
[ -f "$libdir/pkgconfig/ethos.pc" ] || fail "the install has no ethos.pc"

step "no path of the source or build tree in the installed binary and library"
for f in "$prefix/bin/ethos" "$libdir/libethos.a"; do
  if strings "$f" | grep -F -e "$source_dir" -e "$build_dir" > "$work/paths"; then
    head -n 5 "$work/paths" >&2
    fail "$(basename "$f") holds paths of the tree it was built in"
  fi
done

step "the example, built before the prefix moved, decides with the moved prefix's facility policy"
actual=$("$work/embed-build/embed" "$prefix/share/ethos/policies/facility.policy")
[ "$actual" = "$expected_decision" ] || fail "the example printed: $actual"
if strings "$work/embed-build/embed" | grep -F -e "$staged" -e "$source_dir" -e "$build_dir" > "$work/paths"; then
  head -n 5 "$work/paths" >&2
  fail "the example holds the install prefix or a path of the tree"
fi

step "the same program built with pkg-config only (its Cflags give -std=c++20)"
flags=$(PKG_CONFIG_PATH="$libdir/pkgconfig" pkg-config --cflags --libs ethos)
case " $flags " in *" -std=c++20 "*) ;; *) fail "pkg-config --cflags gives no -std=c++20: $flags" ;; esac
# shellcheck disable=SC2086
c++ -O1 -o "$work/embed-pc" "$work/embed-src/embed.cpp" $flags
actual=$("$work/embed-pc" "$prefix/share/ethos/policies/facility.policy")
[ "$actual" = "$expected_decision" ] || fail "the pkg-config build printed: $actual"

ethos="$prefix/bin/ethos"

step "the documentation and the manual pages are installed; every page lints"
for f in api.md diagnostics.md language.md projects.md tuning.md; do
  [ -f "$prefix/share/doc/ethos/$f" ] || fail "the install has no share/doc/ethos/$f"
done
bash "$source_dir/tests/install/man_pages.sh" "$prefix/share/man/man1" "$ethos" > "$work/man.log" || fail "the installed manual pages"

step "ethos --data-dir and --doc-dir print the moved prefix's folders"
[ "$("$ethos" --data-dir)" = "$prefix/share/ethos" ] || fail "ethos --data-dir printed $("$ethos" --data-dir)"
[ "$("$ethos" --doc-dir)" = "$prefix/share/doc/ethos" ] || fail "ethos --doc-dir printed $("$ethos" --doc-dir)"

step "ethos init in an empty folder outside any tree: the new project passes check, test --junit, lint and fmt --check"
mkdir "$work/home"
cd "$work/home"
"$ethos" init st-anne > "$work/init.txt" 2>&1 || { cat "$work/init.txt" >&2; fail "ethos init"; }
cd st-anne
"$ethos" check > "$work/project-check.txt" 2>&1 || { cat "$work/project-check.txt" >&2; fail "ethos check in the new project"; }
"$ethos" test --junit "$work/junit.xml" > "$work/project-test.txt" 2>&1 || { cat "$work/project-test.txt" >&2; fail "ethos test in the new project"; }
grep -q '<testsuite' "$work/junit.xml" || fail "ethos test --junit wrote no report"
"$ethos" lint > "$work/project-lint.txt" 2>&1 || { cat "$work/project-lint.txt" >&2; fail "ethos lint in the new project"; }
"$ethos" fmt --check > "$work/project-fmt.txt" 2>&1 || { cat "$work/project-fmt.txt" >&2; fail "ethos fmt --check in the new project"; }

step "in the new project: a shipped case run by name; a decision served and logged becomes a decision test, which passes, then fails when the character changes; --coverage names the rule the suite never fires"
"$ethos" run case1 --character house > "$work/case1.txt" || fail "ethos run case1 --character house"
diff -u golden/table/house/case1-house.txt "$work/case1.txt" || fail "ethos run case1 printed another run than its golden"
request='{"jsonrpc":"2.0","id":1,"method":"decide","params":{"character":"house","candidates":["record","record_and_call_careworker","snooze"],"blackboard":{"reminder":{"state":"issued","time":17,"medicine":"med_a","followups":4,"snoozes":2},"instruction":"snooze","took_meds":false,"missed":0,"time_since_reminder":1,"timer_medicine":"med_a","time_of_day":"day"}}}'
echo "$request" | "$ethos" serve --decision-log "$work/decisions.jsonl" > "$work/serve-answer.txt" 2> "$work/serve-log.txt" || { cat "$work/serve-log.txt" >&2; fail "ethos serve with a decision log"; }
[ "$(wc -l < "$work/decisions.jsonl")" = 1 ] || fail "the decision log holds $(wc -l < "$work/decisions.jsonl") lines, not 1"
grep -Eq '^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:.]{12}Z ethos serve: logging decisions to ' "$work/serve-log.txt" || { cat "$work/serve-log.txt" >&2; fail "serve did not log its decision log, timestamped"; }
"$ethos" test --record "$work/decisions.jsonl:1" > scenarios/step19.decisions || fail "ethos test --record"
"$ethos" test > "$work/with-decisions.txt" || { cat "$work/with-decisions.txt" >&2; fail "ethos test with the recorded decision test"; }
grep -q '^PASS .*(scenarios/step19.decisions)$' "$work/with-decisions.txt" || fail "the recorded decision test did not run"
tail -n 1 "$work/with-decisions.txt" | grep -qx 'ethos test: 33 passed, 0 failed' || fail "ethos test: $(tail -n 1 "$work/with-decisions.txt")"
cp characters.policy "$work/characters.policy"
sed -i 's/^  wellbeing: 3;$/  wellbeing: 10;/; s/^  risk_propensity: 5;$/  risk_propensity: 0;/' characters.policy
if "$ethos" test scenarios/step19.decisions > "$work/changed.txt"; then fail "the decision test passed a character that decides otherwise"; fi
grep -qF 'scenarios/step19.decisions:6: recommended: expected ["snooze"], actual ["record","record_and_call_careworker","snooze"]' "$work/changed.txt" \
  || { cat "$work/changed.txt" >&2; fail "the failing decision test did not say what changed"; }
cp "$work/characters.policy" characters.policy
rm scenarios/step19.decisions
"$ethos" test --coverage > "$work/coverage.txt" || fail "ethos test --coverage"
grep -qx '  facility.policy:16:1: rule 2 never fired' "$work/coverage.txt" || { cat "$work/coverage.txt" >&2; fail "--coverage did not name rule 2"; }

step "the example, in an environment with only ETHOS_DATA_DIR, then only XDG_DATA_DIRS, loads the project and decides"
strace_bin=$(command -v strace)
for setting in "ETHOS_DATA_DIR=$prefix/share/ethos" "XDG_DATA_DIRS=$work/nowhere:$prefix/share"; do
  env -i "$setting" "$strace_bin" -f -qq -o "$work/embed.strace" -e trace=openat "$work/embed-build/embed" "$work/home/st-anne" \
      > "$work/embed-project.txt" 2>&1 || { cat "$work/embed-project.txt" >&2; fail "the example with only $setting"; }
  [ "$(cat "$work/embed-project.txt")" = "$expected_decision" ] || fail "the example with only $setting printed: $(cat "$work/embed-project.txt")"
  grep -F "\"$prefix/share/ethos/policies/medication/domain.policy\"" "$work/embed.strace" | grep -qv ENOENT \
    || fail "the example with only $setting did not read the medication domain from the moved prefix"
  if grep -F -e "$staged" -e "$source_dir" -e "$build_dir" "$work/embed.strace" > "$work/opened"; then
    head -n 5 "$work/opened" >&2
    fail "the example with only $setting opened the old prefix or a path of the tree"
  fi
done
if [ -e /usr/local/share/ethos ] || [ -e /usr/share/ethos ]; then
  echo "(an ethos is installed in /usr/local or /usr: the example without the variables is not tried)"
else
  if env -i "$work/embed-build/embed" "$work/home/st-anne" > "$work/embed-nowhere.txt" 2>&1; then fail "the example found the shipped data with no variable set"; fi
  grep -q "^ethos: error\[E0808\]: cannot find ethos's shipped data (share/ethos); searched ETHOS_DATA_DIR (not set), /usr/local/share/ethos, /usr/share/ethos" "$work/embed-nowhere.txt" \
  || { cat "$work/embed-nowhere.txt" >&2; fail "the example without the variables did not say where it searched"; }
fi

traced() {   # traced LOG CMD...: runs CMD under strace; fails if it opened a path of the tree
  local log=$1; shift
  strace -f -qq -o "$log" -e trace=%file "$@"
  if grep -F -e "$source_dir" -e "$build_dir" "$log" > "$work/opened"; then
    head -n 5 "$work/opened" >&2
    fail "\`$*\` opened paths of the source or build tree"
  fi
}

step "ethos table outside any project: the shipped example, Table 1"
mkdir "$work/elsewhere"
cd "$work/elsewhere"
traced "$work/table.strace" "$ethos" table > "$work/table.txt"
diff -u "$source_dir/tests/golden/scenarios/table1/table1.txt" "$work/table.txt" || fail "ethos table printed another Table 1"

step "every installed policy and scenario checks where it is installed (the templates are ethos init's)"
mapfile -t shipped < <(find "$prefix/share/ethos" -path "$prefix/share/ethos/templates" -prune -o \
                           -type f \( -name '*.policy' -o -name '*.scenario' \) -print | sort)
[ "${#shipped[@]}" -ge 15 ] || fail "only ${#shipped[@]} policies and scenarios are installed"
traced "$work/check_all.strace" "$ethos" check "${shipped[@]}" > "$work/check_all.txt" 2>&1 || { cat "$work/check_all.txt" >&2; fail "an installed file does not check"; }
grep -q "; no problems$" "$work/check_all.txt" || { cat "$work/check_all.txt" >&2; fail "ethos check: $(tail -n 1 "$work/check_all.txt")"; }
[ ! -e "$prefix/share/ethos/policies/reference.policy" ] || fail "the reference policy, a test of the source tree, is installed"

step "ethos test --update refuses to rewrite the shipped example"
if "$ethos" test --update > /dev/null 2> "$work/update.err"; then fail "ethos test --update wrote into the install"; fi
grep -q "would rewrite the golden files of the shipped example" "$work/update.err" || { cat "$work/update.err" >&2; fail "no reason given"; }

step "ethos test in a copied project tests the copy, and only the copy"
cp -r "$prefix/share/ethos" "$work/copy"
cd "$work/copy/scenarios"
traced "$work/test.strace" "$ethos" test > "$work/test.txt" || { cat "$work/test.txt" >&2; fail "ethos test failed in a faithful copy"; }
grep -q "passed, 0 failed" "$work/test.txt" || fail "ethos test: $(tail -n 1 "$work/test.txt")"
grep -F "$work/copy" "$work/test.strace" > /dev/null || fail "ethos test did not read the copy"
# It may look at its own binary and at whether share/ethos exists (the import path's last folder)
# and holds the data (its ethos.toml and policies/, looked at, not read: cli/project.cpp).
if grep -F "$prefix/" "$work/test.strace" | grep -v -e "$prefix/bin/ethos\"" -e "$prefix/share/ethos\"" \
     | grep -v -E "^[0-9]+ +(newfstatat|statx|stat|lstat)\((AT_FDCWD, )?\"$prefix/share/ethos/(ethos.toml|policies)\"" > "$work/opened"; then
  head -n 5 "$work/opened" >&2
  fail "ethos test in the copy read the installed files"
fi
sed -i 's/expect behaviour_id() == 2;/expect behaviour_id() == 5;/' "$work/copy/scenarios/case1.scenario"
if "$ethos" test > "$work/broken.txt"; then fail "ethos test passed a copy with a broken expectation"; fi
grep -q "^FAIL case1" "$work/broken.txt" || { cat "$work/broken.txt" >&2; fail "the broken expectation was not reported"; }

step "a facility's policy imports the shipped medication domain by name"
mkdir -p "$work/facility"
cat > "$work/facility/ethos.toml" <<'EOF'
name = "st-anne"
policy = "st-anne.policy"
EOF
cat > "$work/facility/st-anne.policy" <<'EOF'
import "policies/medication/domain.policy";
EOF
cd "$work/facility"
traced "$work/check.strace" "$ethos" check st-anne.policy > "$work/check.txt" 2>&1 || { cat "$work/check.txt" >&2; fail "the import along the search path"; }
grep -F "$prefix/share/ethos/policies/medication/domain.policy" "$work/check.strace" > /dev/null || fail "the domain was not read from share/ethos"
echo "ok"
