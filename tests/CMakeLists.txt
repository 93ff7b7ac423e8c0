find_package(doctest REQUIRED CONFIG)
add_compile_options(${ETHOS_TEST_COMPILE_OPTIONS})   # CMakeLists.txt
include(doctest)

# The codes the suite makes ethos emit are logged here (grammar/code_log.hpp) and checked after
# every other test by tests/codes/check_codes.py (the end of this file).
set(ethos_code_log ${PROJECT_BINARY_DIR}/emitted-codes.log)
set(ethos_suite_properties SKIP_RETURN_CODE 77 FIXTURES_REQUIRED ethos_codes ENVIRONMENT "ETHOS_CODE_LOG=${ethos_code_log}")

add_executable(ethos_tests
  main.cpp
  grammar_test.cpp
  diagnostics_test.cpp
  format_test.cpp
  value_format_test.cpp
  value_test.cpp
  checker_test.cpp
  descriptors_test.cpp
  layers_test.cpp
  vocabulary_test.cpp
  governor_test.cpp
  branches_test.cpp
  knowledge_test.cpp
  feature_kinds_test.cpp
  knowledge_sets_test.cpp
  selection_test.cpp
  numerics_test.cpp
  render_test.cpp
  scenario_test.cpp
  fuzz_regressions_test.cpp
  tuning_test.cpp
  atlas_test.cpp
  lint_test.cpp
  golden.cpp
  faults_test.cpp
  limits_test.cpp
  docs_test.cpp
  digest_test.cpp
  integers_test.cpp
  budgets_test.cpp
  builtins_test.cpp
  reductions_test.cpp
  kernel_test.cpp
  list_pool_test.cpp
  baseline_test.cpp
  test_command_test.cpp
  support/loaded_governor.cpp
  support/loaded_run.cpp)
target_link_libraries(ethos_tests PRIVATE ethos_internals ethos_medication_baseline doctest::doctest)
target_compile_definitions(ethos_tests PRIVATE
  ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ETHOS_BINARY="$<TARGET_FILE:ethos>")
add_dependencies(ethos_tests ethos)
# A test case that skips (tests/support/skip.hpp) exits 77: ctest reports it as skipped.
doctest_discover_tests(ethos_tests PROPERTIES ${ethos_suite_properties})

# The rules of the suites' main (tests/support/doctest_main.hpp), each shown to fire.
add_executable(ethos_selftest support/selftest/selftest.cpp)
target_include_directories(ethos_selftest PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ethos_selftest PRIVATE doctest::doctest)
set(ethos_expect ${PROJECT_SOURCE_DIR}/tests/support/selftest/expect.sh)
add_test(NAME "suite rules: a test case that asserts passes"
         COMMAND bash ${ethos_expect} 0 "test cases: 1 \\| 1 passed" $<TARGET_FILE:ethos_selftest> "--test-case=selftest: a case that asserts passes")
add_test(NAME "suite rules: a test case that runs no assertion and does not skip fails"
         COMMAND bash ${ethos_expect} 1 "\"selftest: a case that asserts nothing\" ran no assertion and did not call skip\\(\\)"
                 $<TARGET_FILE:ethos_selftest> "--test-case=selftest: a case that asserts nothing")
add_test(NAME "suite rules: a test case that skips exits 77 with its reason"
         COMMAND bash ${ethos_expect} 77 "^skipped: the planted reason$" $<TARGET_FILE:ethos_selftest> "--test-case=selftest: a case that skips")
add_test(NAME "suite rules: a run where one case skips and another passes is a pass"
         COMMAND bash ${ethos_expect} 0 "skipped: the planted reason" $<TARGET_FILE:ethos_selftest>
                 "--test-case=selftest: a case that skips,selftest: a case that asserts passes")
add_test(NAME "suite rules: a failing test case fails"
         COMMAND bash ${ethos_expect} 1 "CHECK\\( 1 \\+ 1 == 3 \\)" $<TARGET_FILE:ethos_selftest> "--test-case=selftest: a case that fails")
add_test(NAME "suite rules: a filter that matches nothing fails"
         COMMAND bash ${ethos_expect} 1 "no test case matches the filter" $<TARGET_FILE:ethos_selftest> "--test-case=selftest: no such case")

# The shipped scenarios and Table 1 against their golden outputs (tests/golden), exactly as a user
# runs them: `ethos test` with no argument, in the project of ethos.toml.
add_test(NAME "scenarios: expectations and golden outputs of the shipped scenarios and Table 1"
         COMMAND ethos test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every shipped source a facility reads or copies is in the canonical layout (grammar/formatter.hpp),
# checked as a user checks their own: `ethos fmt --check`.
file(GLOB_RECURSE ethos_shipped_sources CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}
     ${PROJECT_SOURCE_DIR}/stdlib/*.policy ${PROJECT_SOURCE_DIR}/policies/*.policy
     ${PROJECT_SOURCE_DIR}/scenarios/*.scenario ${PROJECT_SOURCE_DIR}/templates/*.policy
     ${PROJECT_SOURCE_DIR}/templates/*.scenario)
list(SORT ethos_shipped_sources)
add_test(NAME "fmt: every shipped .policy and .scenario file is in the canonical layout"
         COMMAND ethos fmt --check ${ethos_shipped_sources}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# No heap allocation per decision in steady state: a count, not a timing (bench/decision_bench).
# Skipped without ../shared (the replayed calls) and under a sanitizer (which owns operator new).
if(TARGET decision_bench)
  add_test(NAME "bench: a decision allocates nothing in steady state (the 195 reference calls, replayed)"
           COMMAND decision_bench --allocations 3)
  set_tests_properties("bench: a decision allocates nothing in steady state (the 195 reference calls, replayed)"
                       PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The public API (include/ethos/) as an embedder uses it: only the installed headers, linked to
# ethos_api. Reference traces are read at run time (tests/support/reference.hpp; skipped when absent).
add_executable(ethos_api_tests
  api/main.cpp
  api/diagnostics_test.cpp
  api/policy_test.cpp
  api/handles_test.cpp
  api/lists_test.cpp
  api/hostile_test.cpp
  api/equivalence_test.cpp
  api/threads_test.cpp
  api/moves_test.cpp
  api/scenarios_test.cpp
  api/project_test.cpp
  api/verdict_test.cpp
  api/result_test.cpp
  api/service_test.cpp
  api/level_test.cpp)
target_link_libraries(ethos_api_tests PRIVATE ethos::engine doctest::doctest)
target_include_directories(ethos_api_tests PRIVATE ${PROJECT_SOURCE_DIR})   # for tests/support/ only
target_compile_definitions(ethos_api_tests PRIVATE
  ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(ethos_api_tests PROPERTIES ${ethos_suite_properties})

if(ETHOS_BUILD_EXAMPLES)
  # What docs/api.md shows an embedder, built and run here so that the page cannot go stale.
  add_test(NAME "examples: the embedding example decides the paper's case 1 at step 19 and explains"
           COMMAND embed ${PROJECT_SOURCE_DIR}/policies/facility.policy)
  set_tests_properties("examples: the embedding example decides the paper's case 1 at step 19 and explains" PROPERTIES PASS_REGULAR_EXPRESSION
    "^snooze: The action snooze breaks no rule\\. Experts consider this action undesirable in this context \\(cases 19, 22, 20\\), but it does not reduce wellbeing by a considerable amount and its outcome is within the accepted risk level, so the PSRB system does not restrict it and the action remains acceptable\\.\n$")
endif()

# What docs/serve.md shows a robot stack: a Python client of `ethos serve`, run as a user runs it.
add_test(NAME "examples: the Python client of ethos serve decides the paper's case 1 at step 19 and explains"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/serve/client.py $<TARGET_FILE:ethos>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("examples: the Python client of ethos serve decides the paper's case 1 at step 19 and explains" PROPERTIES PASS_REGULAR_EXPRESSION
  "(^|\n)snooze: The action snooze breaks no rule\\. Experts consider this action undesirable in this context \\(cases 19, 22, 20\\), but it does not reduce wellbeing by a considerable amount and its outcome is within the accepted risk level, so the PSRB system does not restrict it and the action remains acceptable\\.\n")

# `ethos serve` over loopback TCP, a Unix socket and stdio, with concurrent and hostile clients,
# reloads under load and draining, and the audit trail: the timestamped log, the decision log,
# the socket's mode and group (tests/serve/serve_test.py).
add_test(NAME "serve: concurrent clients on TCP and a Unix socket, malformed lines, disconnects, reloads under load, SIGHUP and SIGTERM, the decision log"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/serve/serve_test.py $<TARGET_FILE:ethos> ${PROJECT_SOURCE_DIR})

# Files that are FIFOs, folders or links to nothing where ethos reads or writes one: refused by
# name and never waited on, while a pipe with its reader stays usable (tests/files/files_test.py).
add_test(NAME "files: a FIFO no process reads, a folder or a dangling link, where ethos writes or reads a file, is refused at once by name"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/files/files_test.py $<TARGET_FILE:ethos> ${PROJECT_SOURCE_DIR})

# The installed tree as a user meets it (tests/install/installed.sh). A sanitized library cannot
# be linked by a plain build of the example, so this runs in the ordinary build only.
if(ETHOS_SANITIZE STREQUAL "OFF" AND NOT ETHOS_FUZZ)
  add_test(NAME "install: find_package and pkg-config builds of the example, a relocatable CLI that opens nothing of the tree"
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/installed.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  # A care home's project from `ethos init` to a changed, re-tested table (tests/facility/facility.sh),
  # traced with strace, under which LeakSanitizer cannot run.
  add_test(NAME "facility: ethos init, then a new character, rule and case through check, table, test --update, tune, lint, sweep and fmt, writing only in the project"
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/facility/facility.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
endif()

# The manual pages the build writes (cli/manual.hpp): one per command, each linted by groff.
add_test(NAME "man: ethos(1) and a page for each command, every flag of --help on it, none with a groff warning"
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/man_pages.sh ${PROJECT_BINARY_DIR}/share/man/man1 $<TARGET_FILE:ethos>)

# `ethos schema` says exactly what `ethos decide` accepts: validated with Debian's python3-jsonschema
# over every governor call of the paper's 24 runs and hostile variants (tests/schema/validate.py).
add_test(NAME "schema: the JSON Schema of a policy's request and ethos decide agree on every call of the 24 runs and on hostile requests"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/schema/validate.py $<TARGET_FILE:ethos> ${PROJECT_SOURCE_DIR})

# Every test above logs the codes it makes ethos emit; the log starts empty, and after the whole
# suite every code of docs/diagnostics.md must be in it (a partial run, `ctest -R …`, skips that).
get_property(ethos_plain_tests DIRECTORY PROPERTY TESTS)
# (Not the install and facility tests: they trace with strace every file ethos opens, a log too.)
foreach(test ${ethos_plain_tests})
  if(NOT test MATCHES "^(suite rules|install|facility): ")
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED ethos_codes ENVIRONMENT "ETHOS_CODE_LOG=${ethos_code_log}")
  endif()
endforeach()
add_test(NAME "codes: the log of emitted diagnostic codes starts empty" COMMAND ${CMAKE_COMMAND} -E rm -f ${ethos_code_log})
set_tests_properties("codes: the log of emitted diagnostic codes starts empty" PROPERTIES FIXTURES_SETUP ethos_codes)
add_test(NAME "codes: the suite emits every code of docs/diagnostics.md, and only those"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/codes/check_codes.py ${ethos_code_log} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:ethos_tests> $<TARGET_FILE:ethos_api_tests>)
set_tests_properties("codes: the suite emits every code of docs/diagnostics.md, and only those"
                     PROPERTIES FIXTURES_CLEANUP ethos_codes SKIP_RETURN_CODE 77)
# The check itself, on a planted log and a planted docs/diagnostics.md, with the selftest binary's
# four cases: it fails on a documented code that nothing emitted, and skips after a partial run.
set(ethos_codes_planted ${PROJECT_BINARY_DIR}/codes-selftest)
file(WRITE ${ethos_codes_planted}/docs/diagnostics.md "| code | meaning |\n|---|---|\n| E0100 | emitted |\n| E0101 | never emitted |\n")
file(WRITE ${ethos_codes_planted}/full.log "E0100\nran:selftest: a case that asserts passes\nran:selftest: a case that asserts nothing\nran:selftest: a case that skips\nran:selftest: a case that fails\n")
file(WRITE ${ethos_codes_planted}/partial.log "E0100\nE0101\nran:selftest: a case that asserts passes\n")
add_test(NAME "codes: the check fails on a documented code that no test made ethos emit"
         COMMAND bash ${ethos_expect} 1 "FAIL E0101 is documented in docs/diagnostics.md, but no test made ethos emit it"
                 /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/codes/check_codes.py ${ethos_codes_planted}/full.log ${ethos_codes_planted}
                 $<TARGET_FILE:ethos_selftest>)
add_test(NAME "codes: the check skips after a partial run of the suite"
         COMMAND bash ${ethos_expect} 77 "^skipped: a partial run \\(1 of 4 doctest cases ran\\)"
                 /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/codes/check_codes.py ${ethos_codes_planted}/partial.log ${ethos_codes_planted}
                 $<TARGET_FILE:ethos_selftest>)

# CPython's random.Random reproduced (engine/numerics/python_random.hpp): 110 seeds of draws
# compared with Debian's python3 (tests/random/python_random.py); skipped, never passed, without it.
# The driver needs only the generator, compiled in: nothing else of the engine is linked.
add_executable(python_random_driver random/driver.cpp ${PROJECT_SOURCE_DIR}/engine/numerics/python_random.cpp)
target_include_directories(python_random_driver PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME "random: random, randrange, choice, getrandbits and shuffle draw what python3's random.Random draws, for 110 seeds and through ethos run"
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/random/python_random.sh $<TARGET_FILE:python_random_driver>
                 $<TARGET_FILE:ethos> ${PROJECT_SOURCE_DIR}/tests/random/draws.scenario)
set_tests_properties("random: random, randrange, choice, getrandbits and shuffle draw what python3's random.Random draws, for 110 seeds and through ethos run"
                     PROPERTIES SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "^ok: 110 seeds.*draws.scenario replayed")
target_sources(ethos_tests PRIVATE random/python_random_test.cpp)
