find_package(CLI11 REQUIRED CONFIG)
# The command line's parsing and subcommands (run_app, cli/app.hpp) are a library of their own, so
# that the fuzz target of the command line (fuzz/cli.cpp) calls the same code; the binary is
# main() (main.cpp) over it.
add_library(ethos_cli STATIC app.cpp project.cpp check.cpp fmt.cpp dump.cpp decide.cpp schema.cpp session.cpp run.cpp table.cpp test.cpp init.cpp diff.cpp analysis.cpp tune.cpp sweep.cpp lint.cpp serve.cpp)
target_link_libraries(ethos_cli PUBLIC ethos_internals ethos_server CLI11::CLI11)
# The shipped example (share/ethos) is found from the binary's own place, never by an absolute path.
file(RELATIVE_PATH ethos_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ethos)
target_compile_definitions(ethos_cli PRIVATE ETHOS_DATA_FROM_BIN="${ethos_data_from_bin}" ETHOS_VERSION="${PROJECT_VERSION}")
add_executable(ethos main.cpp)
target_link_libraries(ethos PRIVATE ethos_cli)
# The binary lands at build/ethos, where the README and the tests expect it.
set_target_properties(ethos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The manual pages, ethos(1) and ethos-COMMAND(1) (cli/manual.hpp): written by the binary from its
# own definition of the commands, so that they cannot drift from it; installed in share/man/man1.
target_sources(ethos_cli PRIVATE manual.cpp)
set(ethos_man_dir ${PROJECT_BINARY_DIR}/share/man/man1)
add_custom_command(OUTPUT ${ethos_man_dir}/ethos.1
                   COMMAND ${CMAKE_COMMAND} -E rm -rf ${ethos_man_dir}
                   COMMAND ethos --write-man-pages ${ethos_man_dir}
                   DEPENDS ethos COMMENT "Writing the manual pages into share/man/man1" VERBATIM)
add_custom_target(ethos_man_pages ALL DEPENDS ${ethos_man_dir}/ethos.1)
