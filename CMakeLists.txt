cmake_minimum_required(VERSION 3.25)
project(ethos VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ETHOS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ETHOS_BUILD_TESTS "Build the test suite" ON)
option(ETHOS_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; see tools/fuzz)" OFF)

find_package(pegtl 3.2.7 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

add_compile_options(-Wall -Wextra -Werror -Wpedantic)
if(ETHOS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the standard library's .policy files are found at run time (overridable by ETHOS_STDLIB).
set(ETHOS_STDLIB_DIR "${CMAKE_SOURCE_DIR}/stdlib")

add_subdirectory(grammar)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(api)
add_subdirectory(cli)
add_subdirectory(bench)
if(ETHOS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(ETHOS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
