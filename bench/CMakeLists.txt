# Benchmarks: built with the project, run by hand (no timing is part of ctest; these machines are
# noisy). decision_bench --allocations, a count, is: tests/CMakeLists.txt.
# docs/performance.md says what each measures and how to read it.
find_package(benchmark REQUIRED)
add_compile_options(${ETHOS_BENCH_COMPILE_OPTIONS})   # CMakeLists.txt
# ethos against the hand-specialised baseline, side by side (Google Benchmark), with the counting
# allocator that makes "no allocation per decision" a number.
add_executable(decision_bench decision_bench.cpp support/counting_allocator.cpp)
target_link_libraries(decision_bench PRIVATE ethos_internals ethos_medication_baseline benchmark::benchmark)
target_compile_definitions(decision_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A sanitizer's runtime owns operator new (clang's links its own in statically): there the bench
# counts nothing, and says so.
if(NOT ETHOS_SANITIZE STREQUAL "OFF")
  target_compile_definitions(decision_bench PRIVATE ETHOS_BENCH_NO_COUNTING)
endif()
add_executable(governor_bench governor_bench.cpp)
target_link_libraries(governor_bench PRIVATE ethos_internals)
target_compile_definitions(governor_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(table_bench table_bench.cpp)
target_link_libraries(table_bench PRIVATE ethos_internals)
target_compile_definitions(table_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(tune_bench tune_bench.cpp)
target_link_libraries(tune_bench PRIVATE ethos_internals)
target_compile_definitions(tune_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# serve_bench talks to the real `ethos` binary (a separate process), so it needs the CLI.
if(TARGET ethos)
  find_package(Threads REQUIRED)
  add_executable(serve_bench serve_bench.cpp)
  target_link_libraries(serve_bench PRIVATE nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
  target_compile_definitions(serve_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ETHOS_BINARY="$<TARGET_FILE:ethos>")
  add_dependencies(serve_bench ethos)
  # scale_bench, too, times the binary, as a user runs `ethos check` and `ethos lint`.
  add_executable(scale_bench scale_bench.cpp)
  target_compile_definitions(scale_bench PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ETHOS_BINARY="$<TARGET_FILE:ethos>")
  add_dependencies(scale_bench ethos)
endif()
