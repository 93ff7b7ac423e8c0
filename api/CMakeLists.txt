# The facade: the public API of include/ethos/ over the one pipeline (pipeline.hpp). Everything
# that embeds ethos — the CLI, the tests, the benches, the fuzz targets — links this.
add_library(ethos_api STATIC pipeline.cpp policy.cpp blackboard.cpp decider.cpp json.cpp scenarios.cpp)
target_link_libraries(ethos_api PUBLIC ethos_engine ethos_render nlohmann_json::nlohmann_json)
add_library(ethos::engine ALIAS ethos_api)
