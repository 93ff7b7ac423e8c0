# Renderers: decisions, traces, timelines, regions, atlases and lint reports as text, JSON and SVG.
add_library(ethos_render OBJECT decision.cpp number.cpp run_json.cpp run_text.cpp run_svg.cpp region_text.cpp tuning.cpp svg.cpp atlas_csv.cpp atlas_svg.cpp atlas_text.cpp lint.cpp table_text.cpp table_data.cpp)
target_link_libraries(ethos_render PUBLIC ethos_engine nlohmann_json::nlohmann_json)
