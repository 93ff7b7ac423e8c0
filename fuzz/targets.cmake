# The fuzz targets, each fuzz/<name>.cpp with its kept corpus in fuzz/corpus/<name>/ (tools/fuzz
# lists them in the same order): built for libFuzzer by fuzz/CMakeLists.txt, and replayed in every
# build with tests by fuzz/replay/CMakeLists.txt. The last two call the command line's code
# (ethos_cli): only with ETHOS_BUILD_CLI.
set(ETHOS_FUZZ_ENGINE_TARGETS parser check format cases decide scenario serve retrieval arith blackboard handles project lifecycle)
set(ETHOS_FUZZ_CLI_TARGETS sweep cli)
