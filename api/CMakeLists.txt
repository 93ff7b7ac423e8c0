# The facade: the public API of include/ethos/ over the one pipeline (pipeline.hpp).
add_library(ethos_api OBJECT pipeline.cpp policy.cpp blackboard.cpp decider.cpp json.cpp scenarios.cpp project.cpp project_template.cpp service.cpp decision_tests.cpp)
target_link_libraries(ethos_api PUBLIC ethos_engine ethos_render nlohmann_json::nlohmann_json)
# toml++ reads ethos.toml, the project file. It is used header-only: Debian's CMake package names a
# shared library that the -dev package does not ship.
find_path(ETHOS_TOMLPLUSPLUS_INCLUDE toml++/toml.h REQUIRED)
target_include_directories(ethos_api PRIVATE ${ETHOS_TOMLPLUSPLUS_INCLUDE})
