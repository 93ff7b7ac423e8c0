# The kept fuzz corpora as regression tests, in every build with tests: each target of
# fuzz/targets.cmake built with the plain driver replay.cpp instead of libFuzzer (any compiler,
# with or without sanitizers), and one ctest test per target that replays fuzz/corpus/<name>/.
# A crash fails the test, naming its input; planted.cpp shows that it does.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
add_compile_options(${ETHOS_TEST_COMPILE_OPTIONS})   # CMakeLists.txt

# The targets that read their choices with FuzzedDataProvider take it from Debian's
# libclang-rt-14-dev (tools/install-deps), a header of its own. Only that header is put on the
# include path: the folder it lives in also holds clang's own stddef.h and friends.
file(GLOB ethos_fdp_candidates /usr/lib/llvm-*/lib/clang/*/include/fuzzer/FuzzedDataProvider.h)
list(SORT ethos_fdp_candidates)
list(POP_BACK ethos_fdp_candidates ethos_fdp_header)
if(NOT ethos_fdp_header)
  message(FATAL_ERROR "fuzz/replay: fuzzer/FuzzedDataProvider.h not found (Debian's libclang-rt-14-dev; bash tools/install-deps)")
endif()
configure_file(${ethos_fdp_header} ${CMAKE_CURRENT_BINARY_DIR}/include/fuzzer/FuzzedDataProvider.h COPYONLY)

set(ethos_replay_names ${ETHOS_FUZZ_ENGINE_TARGETS})
if(TARGET ethos_cli)
  list(APPEND ethos_replay_names ${ETHOS_FUZZ_CLI_TARGETS})
endif()
# The driver is compiled once and linked into every target.
add_library(ethos_replay_driver OBJECT replay.cpp)
foreach(name ${ethos_replay_names})
  add_executable(fuzz_replay_${name} ../${name}.cpp $<TARGET_OBJECTS:ethos_replay_driver>)
  target_link_libraries(fuzz_replay_${name} PRIVATE ethos_internals)
  target_include_directories(fuzz_replay_${name} SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
  target_compile_definitions(fuzz_replay_${name} PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name IN_LIST ETHOS_FUZZ_CLI_TARGETS)
    target_link_libraries(fuzz_replay_${name} PRIVATE ethos_cli)
  endif()
  set(test "fuzz: every input of the kept corpus fuzz/corpus/${name} replays through its target without a finding")
  add_test(NAME ${test} COMMAND fuzz_replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  # A hang is a finding too (libFuzzer's -timeout): the slowest corpus replays in seconds.
  set_tests_properties(${test} PROPERTIES TIMEOUT 300)
endforeach()

add_executable(fuzz_replay_planted planted.cpp $<TARGET_OBJECTS:ethos_replay_driver>)
set(ethos_expect ${PROJECT_SOURCE_DIR}/tests/support/selftest/expect.sh)
add_test(NAME "fuzz: the replay fails on a planted crashing input and names it"
         COMMAND bash ${ethos_expect} 134 "replaying [^ ]*/planted/crash"
                 $<TARGET_FILE:fuzz_replay_planted> ${CMAKE_CURRENT_SOURCE_DIR}/planted)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/empty)
add_test(NAME "fuzz: the replay of a folder without inputs fails"
         COMMAND bash ${ethos_expect} 1 "no input to replay" $<TARGET_FILE:fuzz_replay_planted> ${CMAKE_CURRENT_BINARY_DIR}/empty)
