# The engine: the checker (modules, names, types), the compiler and evaluator, the knowledge base,
# the governor, the interpreter and the analyses.

# The standard library is compiled in: each stdlib/**/*.policy becomes a raw string literal, named
# by its path in stdlib/ (compat/python.policy is `std.compat.python`).
file(GLOB_RECURSE ETHOS_STDLIB_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/stdlib/*.policy")
list(SORT ETHOS_STDLIB_FILES)
set(ETHOS_STDLIB_DEFINITIONS "")
set(ETHOS_STDLIB_TABLE "")
set(index 0)
foreach(file IN LISTS ETHOS_STDLIB_FILES)
  file(READ "${file}" text)
  if(text MATCHES "\\)ethos_stdlib\"")
    message(FATAL_ERROR "${file} contains the delimiter of its embedding")
  endif()
  file(RELATIVE_PATH name "${PROJECT_SOURCE_DIR}/stdlib" "${file}")
  string(APPEND ETHOS_STDLIB_DEFINITIONS "constexpr char text${index}[] = R\"ethos_stdlib(${text})ethos_stdlib\";\n")
  string(APPEND ETHOS_STDLIB_TABLE "    {\"${name}\", {text${index}, sizeof text${index} - 1}},\n")
  math(EXPR index "${index} + 1")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ETHOS_STDLIB_FILES})
configure_file(checker/stdlib_embedded.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/stdlib_embedded.cpp" @ONLY)

# Timelines and catalogues of behaviours: parsed by the checker, matched by the interpreter, the
# analyses and the renderers. Below them all, it needs only the grammar's source ranges.
add_library(ethos_catalogue OBJECT catalogue/catalogue.cpp)
target_link_libraries(ethos_catalogue PUBLIC ethos_grammar)

add_library(ethos_engine OBJECT
  "${CMAKE_CURRENT_BINARY_DIR}/stdlib_embedded.cpp"
  compat/python.cpp
  knowledge/cell.cpp
  knowledge/feature_kinds.cpp
  knowledge/fit.cpp
  knowledge/case_base.cpp
  knowledge/case_base_csv.cpp
  knowledge/case_base_json.cpp
  knowledge/case_builder.cpp
  knowledge/retrieval.cpp
  knowledge/selection.cpp
  builtins/registry.cpp
  builtins/docs.cpp
  reductions/registry.cpp
  checker/types.cpp
  checker/loader.cpp
  checker/checker.cpp
  checker/allows.cpp
  checker/evaluator.cpp
  checker/describe.cpp
  checker/type_resolution.cpp
  checker/declarations.cpp
  checker/expressions.cpp
  checker/expression_names.cpp
  checker/expression_calls.cpp
  checker/narrowing.cpp
  checker/statements.cpp
  checker/expansion.cpp
  checker/opt_in.cpp
  checker/stdlib_names.cpp
  compiler/compiler.cpp
  compiler/compile_expressions.cpp
  compiler/compile_governor.cpp
  compiler/compile_world.cpp
  graph/evaluator.cpp
  graph/kernel.cpp
  graph/format.cpp
  governor/governor.cpp
  governor/coverage.cpp
  governor/request.cpp
  scenario/interpreter.cpp
  scenario/timeline.cpp
  scenario/settings.cpp
  scenario/table.cpp
  analysis/trait_use.cpp
  analysis/region.cpp
  analysis/explorer.cpp
  analysis/tune.cpp
  analysis/atlas.cpp
  analysis/sweep.cpp
  analysis/lint.cpp
  numerics/rounding.cpp
  numerics/distribution.cpp
  numerics/python_random.cpp)
target_link_libraries(ethos_engine PUBLIC ethos_grammar ethos_catalogue)
target_link_libraries(ethos_engine PUBLIC Boost::headers)  # Boost.Math: the distributions
target_link_libraries(ethos_engine PUBLIC nanoflann::nanoflann nlohmann_json::nlohmann_json)  # kd-trees for the case base
