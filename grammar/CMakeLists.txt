# Front end: source files, diagnostics, the PEGTL grammar, the AST and the formatter.
add_library(ethos_grammar OBJECT source.cpp diagnostic.cpp code_log.cpp parser.cpp layout.cpp formatter.cpp ast_dump.cpp suggest.cpp digest.cpp read_file.cpp write_file.cpp)
target_link_libraries(ethos_grammar PUBLIC ethos_build_tree taocpp::pegtl fmt::fmt nlohmann_json::nlohmann_json)
# Under the sanitizers at -O1, g++ 12 warns falsely inside PEGTL's unwind_guard, whose
# std::optional of a lambda it cannot see is engaged (-Wmaybe-uninitialized, GCC bug 80635),
# inlined into the parser. The user's build (-O3, no sanitizers) keeps the warning.
if(ETHOS_SANITIZE AND NOT ETHOS_SANITIZE STREQUAL "OFF" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(parser.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
