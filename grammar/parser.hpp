// Source text → AST. Syntax errors become positioned diagnostics; nothing throws out of here.
#pragma once

#include <optional>
#include <string_view>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"

namespace ethos {

inline constexpr std::size_t max_file_bytes = 4u << 20;

// Parses one file already added to `sources`. Returns the module, or nothing after reporting
// the syntax error (the grammar stops at the first one) to `diags`.
std::optional<ast::Module> parse_module(const SourceSet& sources, std::uint32_t file, Diagnostics& diags);
// …numbering its nodes from `ids`, which it advances (ast::NodeCounts): the loader passes one
// counter to every module of a program.
std::optional<ast::Module> parse_module(const SourceSet& sources, std::uint32_t file, Diagnostics& diags, ast::NodeCounts& ids);

// Checks the raw bytes before parsing: size, NUL bytes and UTF-8 validity.
bool validate_encoding(const SourceSet& sources, std::uint32_t file, Diagnostics& diags);

// Grammar self-check for the tests: the number of problems PEGTL's analyze() finds.
std::size_t analyze_grammar();

}  // namespace ethos
