# The hand-written yardstick of the medication governor (medication.hpp): what the benches measure
# ethos's compiled policies against, checked by tests/baseline_test.cpp. Never used by the engine.
# It reuses ethos's one-time numerics at setup only (ethos_internals).
add_compile_options(${ETHOS_BENCH_COMPILE_OPTIONS})   # CMakeLists.txt
add_library(ethos_medication_baseline STATIC medication.cpp medication_load.cpp)
target_link_libraries(ethos_medication_baseline PUBLIC nlohmann_json::nlohmann_json PRIVATE ethos_internals)
target_include_directories(ethos_medication_baseline PUBLIC ${PROJECT_SOURCE_DIR})
# The reference's arithmetic has no fused multiply-adds (SPEC §10).
target_compile_options(ethos_medication_baseline PRIVATE -ffp-contract=off)
