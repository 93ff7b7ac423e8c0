# libFuzzer targets, built with -DETHOS_FUZZ=ON by clang:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DETHOS_FUZZ=ON -DETHOS_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target fuzzers
# tools/fuzz does both, seeds the corpora and runs every target for a given time.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ETHOS_FUZZ needs clang (libFuzzer): CC=clang-14 CXX=clang++-14 cmake -DETHOS_FUZZ=ON …")
endif()

# The layers of libethos.a (the engine and the facade over it) get coverage instrumentation and
# the sanitizers; whatever links them (the fuzz targets, and the ethos binary and the benchmark
# if they are built here) links the sanitizers.
set(ethos_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# The command line's code (ethos_cli, with the server's transports) is instrumented too: the cli
# and sweep targets link it.
set(ethos_fuzz_layers ethos_grammar ethos_catalogue ethos_engine ethos_render ethos_api)
if(TARGET ethos_cli)
  list(APPEND ethos_fuzz_layers ethos_cli ethos_server)
endif()
foreach(layer ${ethos_fuzz_layers})
  target_compile_options(${layer} PRIVATE -fsanitize=fuzzer-no-link ${ethos_fuzz_sanitizers})
endforeach()
target_link_options(ethos_library INTERFACE -fsanitize=address,undefined)

set(ethos_fuzz_targets)
include(targets.cmake)
set(ethos_fuzz_names ${ETHOS_FUZZ_ENGINE_TARGETS})
if(TARGET ethos_cli)
  list(APPEND ethos_fuzz_names ${ETHOS_FUZZ_CLI_TARGETS})
endif()
foreach(name ${ethos_fuzz_names})
  add_executable(fuzz_${name} ${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${ethos_fuzz_sanitizers})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  # The policies and scenarios come through the public API (ethos/ethos.hpp, ethos/scenarios.hpp)
  # or, for a target that fuzzes one stage, api/pipeline.hpp; the standard library is built in.
  target_link_libraries(fuzz_${name} PRIVATE ethos_internals)
  target_compile_definitions(fuzz_${name} PRIVATE ETHOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND ethos_fuzz_targets fuzz_${name})
endforeach()
foreach(name ${ETHOS_FUZZ_CLI_TARGETS})
  if(TARGET fuzz_${name})
    target_link_libraries(fuzz_${name} PRIVATE ethos_cli)
  endif()
endforeach()
add_custom_target(fuzzers DEPENDS ${ethos_fuzz_targets})
