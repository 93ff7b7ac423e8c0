# Front end: source files, diagnostics, the PEGTL grammar, the AST and the formatter.
add_library(ethos_grammar STATIC source.cpp diagnostic.cpp parser.cpp formatter.cpp ast_dump.cpp)
target_include_directories(ethos_grammar PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(ethos_grammar PUBLIC taocpp::pegtl fmt::fmt nlohmann_json::nlohmann_json)
