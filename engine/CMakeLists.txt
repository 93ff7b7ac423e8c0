# The engine: today the checker (names, types, modules); the compiler, governor, knowledge base
# and interpreter join it in later stages of the pipeline.
add_library(ethos_engine STATIC
  knowledge/fit.cpp
  knowledge/case_base.cpp
  knowledge/retrieval.cpp
  checker/types.cpp
  checker/loader.cpp
  checker/checker.cpp
  checker/expressions.cpp
  checker/statements.cpp
  checker/catalogue.cpp
  graph/compiler.cpp
  graph/evaluator.cpp
  governor/governor.cpp
  governor/request.cpp
  scenario/interpreter.cpp
  scenario/timeline.cpp
  scenario/settings.cpp
  analysis/trait_use.cpp
  analysis/region.cpp
  analysis/explorer.cpp
  analysis/tune.cpp
  analysis/atlas.cpp
  analysis/lint.cpp
  numerics/rounding.cpp
  numerics/distribution.cpp)
target_link_libraries(ethos_engine PUBLIC ethos_grammar)
find_package(Boost REQUIRED)  # header-only Boost.Math for the distributions
target_link_libraries(ethos_engine PRIVATE Boost::headers)
find_package(nanoflann REQUIRED CONFIG)  # kd-trees for the knowledge base
target_link_libraries(ethos_engine PRIVATE nanoflann::nanoflann nlohmann_json::nlohmann_json)
