add_executable(ethos main.cpp check.cpp fmt.cpp dump.cpp decide.cpp session.cpp run.cpp table.cpp test.cpp diff.cpp analysis.cpp tune.cpp sweep.cpp lint.cpp)
target_link_libraries(ethos PRIVATE ethos_api CLI11::CLI11)
target_compile_definitions(ethos PRIVATE ETHOS_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  ETHOS_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden" ETHOS_VERSION="${PROJECT_VERSION}")
# The binary lands at build/ethos, where the README and the tests expect it.
set_target_properties(ethos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
