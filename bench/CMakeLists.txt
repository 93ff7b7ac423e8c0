# Benchmarks: built with the project, run by hand (never part of ctest; these machines are noisy).
add_executable(governor_bench governor_bench.cpp)
target_link_libraries(governor_bench PRIVATE ethos_engine nlohmann_json::nlohmann_json)
target_compile_definitions(governor_bench PRIVATE ETHOS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ETHOS_STDLIB_DIR="${ETHOS_STDLIB_DIR}")
add_executable(table_bench table_bench.cpp)
target_link_libraries(table_bench PRIVATE ethos_engine)
target_compile_definitions(table_bench PRIVATE ETHOS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ETHOS_STDLIB_DIR="${ETHOS_STDLIB_DIR}")
