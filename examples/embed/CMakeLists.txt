# A robot-side program that embeds the governor. Standalone, it builds against an installed
# ethos:
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/usr/local && cmake --build build-embed
#   build-embed/embed /usr/local/share/ethos/policies/facility.policy
# Inside the ethos build it uses the library being built (ethos::engine is already a target).
cmake_minimum_required(VERSION 3.25)
project(ethos_embed_example LANGUAGES CXX)

if(NOT TARGET ethos::engine)
  find_package(ethos 0.1 REQUIRED CONFIG)
endif()
add_executable(embed embed.cpp)
target_link_libraries(embed PRIVATE ethos::engine)
