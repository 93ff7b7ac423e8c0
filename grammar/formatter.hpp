// The canonical layout of ethos source, printed from the AST: an expression that does not fit in
// the width breaks at its outermost places first (grammar/layout.hpp). Comments are kept: each is
// printed before the item it preceded, or after it on the same line. Formatting never changes
// meaning: parentheses are added where precedence needs them, and around an `if` or `let` that is
// a condition or a `then` branch, where a reader needs them.
#pragma once

#include <string>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"

namespace ethos {

struct FormatOptions {
    int width = 100;   // the columns a line may take; a longer atom (a string, a comment) overflows
};

std::string format_module(const ast::Module& module, const SourceSet& sources, const FormatOptions& options = {});

// One expression in canonical form, on one line (match arms excepted), for messages and dumps.
std::string format_expr(const ast::Expr& expr);
std::string format_type(const ast::Type& type);

// The tree as an S-expression; with positions, each node is followed by @line:col.
std::string dump_ast(const ast::Module& module, const SourceSet& sources, bool positions);

}  // namespace ethos
