cmake_minimum_required(VERSION 3.25)
project(ethos VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# address (or ON): AddressSanitizer and UndefinedBehaviorSanitizer; thread: ThreadSanitizer.
set(ETHOS_SANITIZE "OFF" CACHE STRING "Build with sanitizers: OFF, address (ON) or thread")
set_property(CACHE ETHOS_SANITIZE PROPERTY STRINGS OFF ON address thread)
# Inside another project (add_subdirectory) only the library and the CLI are built by default.
option(ETHOS_BUILD_CLI "Build the ethos command line" ON)
include(CMakeDependentOption)
# The tests run the command line: without it there are none.
cmake_dependent_option(ETHOS_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL} "ETHOS_BUILD_CLI" OFF)
option(ETHOS_BUILD_BENCHES "Build the benchmarks in bench/" ${PROJECT_IS_TOP_LEVEL})
option(ETHOS_BUILD_EXAMPLES "Build the embedding example in examples/embed/" ${PROJECT_IS_TOP_LEVEL})
option(ETHOS_INSTALL "Generate the install rules (cmake/install.cmake)" ${PROJECT_IS_TOP_LEVEL})
# Developers and CI build with warnings as errors (.ci/run, docs/developing.md); a user's build
# never fails on a warning that a newer compiler invents.
option(ETHOS_WERROR "Treat compiler warnings as errors" OFF)
option(ETHOS_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; see tools/fuzz)" OFF)
# Options for the code that does not ship, after the build type's. The suite's cost is code
# generation, not parsing: a test file at -O2 -g takes twice as long as at -O1 -g1 (line tables
# only), and its run time is the engine's, which keeps the build type's flags. A Debug build keeps
# full debug information in the tests too. The benches and their baseline measure what a user's
# build runs, so they take the build type's flags unless ETHOS_BENCH_COMPILE_OPTIONS says otherwise
# (CI's sanitizer build, where they only compile: -O1).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(ethos_default_test_options "")
else()
  set(ethos_default_test_options "-O1;-g1")
endif()
set(ETHOS_TEST_COMPILE_OPTIONS "${ethos_default_test_options}" CACHE STRING "Extra compile options (a ;-list) for the tests and fuzz replays")
set(ETHOS_BENCH_COMPILE_OPTIONS "" CACHE STRING "Extra compile options (a ;-list) for the benches and their baseline")

find_package(pegtl 3.2.7 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(Boost REQUIRED)                 # header-only: Boost.Math (the Gamma distribution), Boost.Asio (serve)
find_package(nanoflann REQUIRED CONFIG)      # kd-trees for the knowledge base

add_compile_options(-Wall -Wextra -Wpedantic)
if(ETHOS_WERROR)
  add_compile_options(-Werror)
endif()
# No path of the source or build tree reaches a binary (debug information, __FILE__): the CLI and
# the library are relocatable, and an installed ethos never looks into the tree it was built in.
# The build folder without its slash as well: it is every object's compilation directory, which a
# build outside the source tree (cmake -B /elsewhere) would otherwise leave in the debug information.
# Listed first, as g++ tries the maps last to first.
add_compile_options("-ffile-prefix-map=${PROJECT_BINARY_DIR}=." "-ffile-prefix-map=${PROJECT_SOURCE_DIR}/="
                    "-ffile-prefix-map=${PROJECT_BINARY_DIR}/=")
if(ETHOS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(ETHOS_SANITIZE STREQUAL "address" OR ETHOS_SANITIZE STREQUAL "ON")
  # Without UBSan's alignment and null checks: they instrument every dereference and made the build
  # two and a half times as slow to compile, while AddressSanitizer still stops at a null
  # dereference (SEGV) and nothing here reads memory through a pointer of another type.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,null -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(ETHOS_SANITIZE AND NOT ETHOS_SANITIZE STREQUAL "OFF")
  message(FATAL_ERROR "ETHOS_SANITIZE is ${ETHOS_SANITIZE}; expected OFF, address (ON) or thread")
endif()

include(GNUInstallDirs)

# The layers (grammar → catalogue → engine → render → api) are object libraries that see the tree's
# own headers; the one library that ships, libethos.a (ethos::engine), is all of them together and
# shows its users nothing but include/ethos/.
add_library(ethos_build_tree INTERFACE)
target_include_directories(ethos_build_tree INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
add_subdirectory(grammar)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(api)

add_library(ethos_library STATIC
  $<TARGET_OBJECTS:ethos_grammar> $<TARGET_OBJECTS:ethos_catalogue> $<TARGET_OBJECTS:ethos_engine> $<TARGET_OBJECTS:ethos_render> $<TARGET_OBJECTS:ethos_api>)
set_target_properties(ethos_library PROPERTIES OUTPUT_NAME ethos EXPORT_NAME engine LINKER_LANGUAGE CXX)
target_include_directories(ethos_library PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ethos_library PUBLIC cxx_std_20)
target_link_libraries(ethos_library PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
add_library(ethos::engine ALIAS ethos_library)

# What the project's own programs (the CLI, the tests, the benches, the fuzz targets) link: the
# library, and the tree's internal headers with the header-only libraries they include.
add_library(ethos_internals INTERFACE)
target_link_libraries(ethos_internals INTERFACE ethos_library ethos_build_tree taocpp::pegtl fmt::fmt
                      nlohmann_json::nlohmann_json Boost::headers nanoflann::nanoflann)

# The hand-written yardstick of the medication governor, for the benches and its own test.
if(ETHOS_BUILD_BENCHES OR ETHOS_BUILD_TESTS)
  add_subdirectory(bench/baseline)
endif()
include(cmake/share.cmake)
if(ETHOS_BUILD_CLI)
  add_subdirectory(server)
  add_subdirectory(cli)
endif()
if(ETHOS_BUILD_BENCHES)
  add_subdirectory(bench)
endif()
if(ETHOS_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ETHOS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(NOT ETHOS_FUZZ)   # libFuzzer brings its own main
    add_subdirectory(fuzz/replay)
  endif()
endif()
if(ETHOS_BUILD_EXAMPLES)
  add_subdirectory(examples/embed)
endif()
if(ETHOS_INSTALL)
  include(cmake/install.cmake)
endif()
