// The canonical layout of ethos source, printed from the AST. Comments are kept: each is printed
// before the item it preceded, or after it on the same line. Formatting never changes meaning:
// parentheses are added exactly where precedence needs them.
#pragma once

#include <string>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"

namespace ethos {

std::string format_module(const ast::Module& module, const SourceSet& sources);

// One expression in canonical form, on one line (match arms excepted), for messages and dumps.
std::string format_expr(const ast::Expr& expr);
std::string format_type(const ast::Type& type);

// The tree as an S-expression; with positions, each node is followed by @line:col.
std::string dump_ast(const ast::Module& module, const SourceSet& sources, bool positions);

}  // namespace ethos
