# Front end: source files, diagnostics, the PEGTL grammar, the AST and the formatter.
add_library(ethos_grammar OBJECT source.cpp diagnostic.cpp code_log.cpp parser.cpp layout.cpp formatter.cpp ast_dump.cpp suggest.cpp digest.cpp read_file.cpp write_file.cpp)
target_link_libraries(ethos_grammar PUBLIC ethos_build_tree taocpp::pegtl fmt::fmt nlohmann_json::nlohmann_json)
