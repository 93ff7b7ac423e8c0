find_package(CLI11 REQUIRED CONFIG)
add_executable(ethos main.cpp project.cpp check.cpp fmt.cpp dump.cpp decide.cpp schema.cpp session.cpp run.cpp table.cpp test.cpp diff.cpp analysis.cpp tune.cpp sweep.cpp lint.cpp serve.cpp)
target_link_libraries(ethos PRIVATE ethos_internals ethos_server CLI11::CLI11)
# The shipped example (share/ethos) is found from the binary's own place, never by an absolute path.
file(RELATIVE_PATH ethos_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ethos)
target_compile_definitions(ethos PRIVATE ETHOS_DATA_FROM_BIN="${ethos_data_from_bin}" ETHOS_VERSION="${PROJECT_VERSION}")
# The binary lands at build/ethos, where the README and the tests expect it.
set_target_properties(ethos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
