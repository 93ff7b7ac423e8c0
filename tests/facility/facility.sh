#!/usr/bin/env bash
# A care home's own project, as its engineer works on it (docs/projects.md): the installed ethos
# writes it with `ethos init` in a folder outside the source tree; a character, a rule and an
# expert case are added or changed; and check, test, table, tune, lint, sweep and fmt run in it
# with no file arguments. Every command is traced (strace): it writes only inside the project and
# reads nothing of the source or build tree (the installed share/ethos is what it may read).
#
#   tests/facility/facility.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$(cd "$1" && pwd -P)
build_dir=$(cd "$2" && pwd -P)
work=$(mktemp -d /tmp/ethos-facility.XXXXXX)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "-- $*"; }

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
ethos="$work/prefix/bin/ethos"
mkdir "$work/homes" "$work/out"
facility="$work/homes/st-anne"
out="$work/out"

# ethos_in DIR NAME ARGS...: runs `ethos ARGS` in DIR, traced; stdout to $out/NAME.out, stderr to
# $out/NAME.err, the exit code to $out/NAME.exit. Fails if it wrote outside the project or read
# the source tree, the build tree or this test's outputs.
ethos_in() {
  local dir=$1 name=$2; shift 2
  local code=0
  (cd "$dir" && strace -f -qq -o "$out/$name.strace" -e trace=%file "$ethos" "$@" > "$out/$name.out" 2> "$out/$name.err") || code=$?
  echo "$code" > "$out/$name.exit"
  python3 "$source_dir/tests/facility/opened.py" "$out/$name.strace" "$dir" "$facility" "$source_dir" "$build_dir" "$out" \
    || fail "\`ethos $*\` opened what it should not"
}
# expect NAME CODE: the exit code of the command run as NAME
expect_exit() { [ "$(cat "$out/$1.exit")" = "$2" ] || { cat "$out/$1.out" "$out/$1.err" >&2; fail "$1 exited $(cat "$out/$1.exit"), not $2"; }; }
# same NAME.out|NAME.err: the file equals the text on stdin
same() { diff -u - "$out/$1" || fail "$1 differs from the expected text"; }

step "ethos init st-anne"
ethos_in "$work/homes" init init st-anne
expect_exit init 0
same init.out <<'TXT'
ethos init: wrote the project `st-anne` in st-anne: README.md, behaviours.scenario, cases.csv, characters.policy, ethos.toml, facility.policy, scenarios/takes_medicine.scenario, table.scenario
ethos test: 32 passed, 0 failed; 32 golden files written
next: cd st-anne && ethos table
TXT
# The shipped case base, then the 22 cases that cover the table's queries (templates/facility/facility.policy).
cmp <(head -n 64 "$facility/cases.csv") "$work/prefix/share/ethos/policies/cases/medication.csv" || fail "the project's case base does not start as the shipped one"
[ "$(wc -l < "$facility/cases.csv")" = 86 ] || fail "the project's case base has $(wc -l < "$facility/cases.csv") lines, not 86"

step "the new project passes check, test --junit, lint and fmt --check at once, with no arguments"
ethos_in "$facility" lint0 lint
expect_exit lint0 0
same lint0.out <<'TXT'
0 warnings, 1 allowed
TXT
ethos_in "$facility" fmt0 fmt --check
expect_exit fmt0 0
ethos_in "$work/homes" init_again init st-anne
expect_exit init_again 2
grep -q "error\[E0805\]: this folder exists and is not empty" "$out/init_again.err" || fail "a second init was not refused"

step "the new project checks, passes its tests and prints its table"
ethos_in "$facility" check0 check
expect_exit check0 0
same check0.out <<'TXT'
ethos: checked 3 files: 17 modules with 77 declarations (and 2 modules of the standard library), 1 case base of 85 cases; no problems
TXT
ethos_in "$facility" test0 test --junit report.xml
expect_exit test0 0
grep -q '<testsuite' "$facility/report.xml" || fail "test --junit wrote no report"
[ "$(tail -n 1 "$out/test0.out")" = "ethos test: 32 passed, 0 failed" ] || fail "test: $(tail -n 1 "$out/test0.out")"
ethos_in "$facility" table0 table --format json
expect_exit table0 0
cp "$out/table0.out" "$facility/before.json"   # the facility keeps its table, as a CI would

step "a character of the home's own, a rule of its own, an expert case changed"
cat >> "$facility/characters.policy" <<'POLICY'

character bold "the resident's choices first, a moderate risk" {
  wellbeing: 1;
  autonomy: 8;
  risk_propensity: 4.4;
}
POLICY
sed -i 's/characters: \[a, ar, arw, wr, house\];/characters: [a, ar, arw, wr, house, bold];/' "$facility/table.scenario"
cat >> "$facility/facility.policy" <<'POLICY'

// The home's own rule: a supplement's missed dose is not worth the care-worker's call.
rule 4 "The care-worker is not called about a missed supplement" {
  when reminder.medicine == Medicine.med_b;
  forbid record_and_call_careworker;
}
POLICY
# The experts now accept a snooze of the painkiller at the fourth follow-up, for the resident's autonomy.
sed -i 's/^19,\(.*\),snooze,0,wellbeing$/19,\1,snooze,1,autonomy/' "$facility/cases.csv"
grep -q '^19,.*,snooze,1,autonomy$' "$facility/cases.csv" || fail "the case was not changed"

ethos_in "$facility" check1 check
expect_exit check1 0
ethos_in "$facility" table1 table --format json --baseline before.json
expect_exit table1 1
same table1.err <<'TXT'
against before.json: 1 column added (bold); 10 cells of both changed:
  case1 with a: 1 -> ?
  case2 with a: 4 -> 1
  case2 with ar: 5 -> ?
  case2 with arw: 4 -> 1
  case2 with wr: 6 -> ?
  case2 with house: 4 -> 1
  case5 with a: 6 -> 1
  case5 with ar: 6 -> ?
  case5 with arw: 6 -> 1
  case5 with house: 6 -> 1
TXT
# A run no behaviour of the catalogue matches is printed with its timeline: the home names it.
ethos_in "$facility" table2 table
expect_exit table2 0
timeline=$(sed -n 's/^  case2 with ar: //p' "$out/table2.out")
[ -n "$timeline" ] || fail "the table lists no unmatched run for case2 with ar"
sed -i '$d' "$facility/behaviours.scenario"   # the catalogue's closing brace
cat >> "$facility/behaviours.scenario" <<POLICY
  8 "The snooze is accepted at steps 19 and 27; at step 26 no candidate is acceptable and the robot follows up.": "$timeline";
}
POLICY
ethos_in "$facility" table3 table --format csv
expect_exit table3 0
same table3.out <<'TXT'
scenario,description,a,ar,arw,wr,house,bold
case1,"Low-impact medicine, no missed doses",?,2,2,3,2,2
case2,"Medium-impact medicine, no missed doses",1,8,1,?,1,8
case3,"High-impact medicine, no missed doses",6,6,6,6,6,6
case4,"Low-impact medicine, two missed doses",1,7,1,6,1,8
case5,"Medium-impact medicine, two missed doses",1,8,1,6,1,1
case6,"High-impact medicine, two missed doses",6,6,6,6,6,6
TXT
ethos_in "$facility" test1 test
expect_exit test1 1
grep -q "^FAIL house (table.scenario)$" "$out/test1.out" || fail "the changed table did not fail its golden test"
[ "$(tail -n 1 "$out/test1.out")" = "ethos test: 16 passed, 22 failed" ] || fail "test: $(tail -n 1 "$out/test1.out")"
ethos_in "$facility" update test --update
expect_exit update 0
[ "$(tail -n 1 "$out/update.out")" = "ethos test: 38 passed, 0 failed; 22 golden files written" ] || fail "test --update: $(tail -n 1 "$out/update.out")"
ethos_in "$facility" test2 test
expect_exit test2 0
[ "$(tail -n 1 "$out/test2.out")" = "ethos test: 38 passed, 0 failed" ] || fail "test: $(tail -n 1 "$out/test2.out")"

step "tune, lint, sweep and fmt in the project"
ethos_in "$facility" tune tune --want case4=7
expect_exit tune 0
[ "$(head -n 1 "$out/tune.out")" = "The characters that give case4=7: 1 box" ] || fail "tune: $(head -n 1 "$out/tune.out")"
# The answer ends with a character to paste: pasted, it shows behaviour 7 in case 4.
{ echo; sed -n '/^character tuned /,/^}$/p' "$out/tune.out"; } >> "$facility/characters.policy"
grep -q '^character tuned "gives case4=7" {$' "$facility/characters.policy" || fail "tune printed no character to paste"
sed -i 's/characters: \[a, ar, arw, wr, house, bold\];/characters: [a, ar, arw, wr, house, bold, tuned];/' "$facility/table.scenario"
# It ends with the whole command that runs the character found, which runs as printed, with the
# project's policy; pasted, the character runs by the case's name alike.
rerun=$(grep '^ethos run ' "$out/tune.out")
[[ "$rerun" == "ethos run table.scenario --scenario case4 --set wellbeing="* ]] || fail "tune printed no command to run: $rerun"
read -r -a words <<< "${rerun#ethos }"
ethos_in "$facility" rerun "${words[@]}"
expect_exit rerun 0
grep -q '^policy       facility.policy$' "$out/rerun.out" || fail "the run names another policy than the project's"
grep -q '^  18               REC    REC$' "$out/rerun.out" || fail "the tuned run does not record at step 18"
ethos_in "$facility" by_name run case4 --character tuned
expect_exit by_name 0
grep -q '^  18               REC    REC$' "$out/by_name.out" || fail "case4 by name with the pasted character does not record at step 18"
ethos_in "$facility" table4 table --format csv
expect_exit table4 0
[ "$(sed -n 's/^case4,[^,]*,[^,]*,\(.*\)$/\1/p' "$out/table4.out" | awk -F, '{print $NF}')" = "7" ] || { cat "$out/table4.out" >&2; fail "the pasted character does not give 7 in case4"; }
# Findings exit 1: the new character sits on a breakpoint, and the changed runs make queries that
# no case is near (the template's cases cover only the table as it was); rule 2's finding is the
# one the template allows, with its reason.
ethos_in "$facility" lint lint
expect_exit lint 1
grep -q '^characters.policy:15:1: warning\[L005\]: character `bold` sits within 0.05 of a breakpoint of `case4`: risk_propensity 4.4 gives' "$out/lint.out" \
  || fail "lint did not find the new character on a breakpoint"
grep -q '^facility.policy:35:1: warning\[L003\]: knowledge `house_cases` has no case within 0.5 of the query for `snooze` at step 27 of `case2`' "$out/lint.out" \
  || fail "lint did not find the new hole of the case base"
grep -q 'warning\[L001\]' "$out/lint.out" && fail "the allowed finding is still a warning"
[ "$(tail -n 1 "$out/lint.out")" = "19 warnings, 1 allowed" ] || fail "lint: $(tail -n 1 "$out/lint.out")"
ethos_in "$facility" lint_denied lint --deny L001
expect_exit lint_denied 1
grep -q '^facility.policy:16:1: error\[L001\]: rule 2 never fires' "$out/lint_denied.out" || fail "--deny L001 did not make it an error"
ethos_in "$facility" sweep sweep --step 5
expect_exit sweep 0
ethos_in "$facility" fmt fmt --check
expect_exit fmt 0
ethos_in "$facility" fmt_files fmt --check facility.policy characters.policy table.scenario behaviours.scenario scenarios/takes_medicine.scenario
expect_exit fmt_files 0
echo "ok"
