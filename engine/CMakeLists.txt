# The engine: today the checker (names, types, modules); the compiler, governor, knowledge base
# and interpreter join it in later stages of the pipeline.
add_library(ethos_engine STATIC
  checker/types.cpp
  checker/loader.cpp
  checker/checker.cpp
  checker/expressions.cpp
  checker/statements.cpp)
target_link_libraries(ethos_engine PUBLIC ethos_grammar)
