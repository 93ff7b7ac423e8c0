// Narrowing: where a `none` test holds, its path has its plain type, so that an evaluator writes
// `v.utility != none and v.utility >= v.positive` with no fallback. The tests are `P != none` and
// `P == none` (which narrows where it fails), under `not`, `and` and `or`; they narrow the right
// operand of `and` (where the left holds) and of `or` (where it fails), the branches of `if`, and
// a reduction's body by its `where`. The graph needs nothing: a present optional is its value.
#include "engine/checker/expressions_impl.hpp"

namespace ethos::check {

// A path: a local, an input, a definition, a constant or a name of the world, then fields of
// records or agents. None changes while an expression is evaluated (only statements assign), so
// a test made in an expression holds in the rest of it. Its type is the checked one.
std::optional<Narrowed> ExprChecker::stable_path(const ast::Expr& e) {
    if (e.kind == ast::ExprKind::name) {
        const std::string& n = e.name.text;
        const std::vector<Local>& locals = c_.locals();
        for (std::size_t i = locals.size(); i-- > 0;)
            if (locals[i].name == n) return Narrowed{n, i, c_.out().type_of(e)};
        if (world_name(n)) return Narrowed{n, std::nullopt, c_.out().type_of(e)};
        const std::vector<std::uint32_t> found = c_.lookup_all(cx_.module, n);
        if (found.empty()) return std::nullopt;
        const SymbolKind kind = c_.sym(found.front()).kind;
        if (kind != SymbolKind::input && kind != SymbolKind::definition && kind != SymbolKind::constant) return std::nullopt;
        return Narrowed{n, std::nullopt, c_.out().type_of(e)};
    }
    if (e.kind == ast::ExprKind::field) {
        const ast::Expr& base = *e.operands[0];
        const TypeKind kind = t_.kind(t_.strip_optional(c_.out().type_of(base)));
        if (kind != TypeKind::record && kind != TypeKind::agent) return std::nullopt;   // not a bin's, nor an enum member
        std::optional<Narrowed> path = stable_path(base);
        if (!path) return std::nullopt;
        path->path += ".";
        path->path += e.name.text;
        path->type = c_.out().type_of(e);
        return path;
    }
    return std::nullopt;
}

// The paths that are not `none` where `condition` is `holds`, with their plain types.
std::vector<Narrowed> ExprChecker::narrowed_when(const ast::Expr& condition, bool holds) {
    if (condition.kind == ast::ExprKind::unary && condition.op == "not") return narrowed_when(*condition.operands[0], !holds);
    if (condition.kind != ast::ExprKind::binary) return {};
    const ast::Expr& l = *condition.operands[0];
    const ast::Expr& r = *condition.operands[1];
    if ((condition.op == "and" && holds) || (condition.op == "or" && !holds)) {
        std::vector<Narrowed> both = narrowed_when(l, holds);
        for (Narrowed& n : narrowed_when(r, holds)) both.push_back(std::move(n));
        return both;
    }
    if (condition.op != "!=" && condition.op != "==") return {};
    if ((condition.op == "!=") != holds) return {};
    const ast::Expr* tested = l.kind == ast::ExprKind::none ? &r : r.kind == ast::ExprKind::none ? &l : nullptr;
    if (!tested) return {};
    std::optional<Narrowed> path = stable_path(*tested);
    if (!path || !t_.is_optional(path->type)) return {};
    path->type = t_.strip_optional(path->type);
    return {std::move(*path)};
}

// The none test that holds here for `e`'s path, if one does.
const Narrowed* ExprChecker::narrowing_of(const ast::Expr& e) {
    if (c_.narrowed().empty() || (e.kind != ast::ExprKind::name && e.kind != ast::ExprKind::field)) return nullptr;
    const std::optional<Narrowed> path = stable_path(e);
    if (!path) return nullptr;
    const std::vector<Narrowed>& facts = c_.narrowed();
    for (auto it = facts.rbegin(); it != facts.rend(); ++it)
        if (it->path == path->path && it->local == path->local) return &*it;
    return nullptr;
}

// `type`, or the plain type when a none test that holds here has narrowed `e`'s path.
TypeId ExprChecker::narrowed_type(const ast::Expr& e, TypeId type) {
    if (!t_.is_optional(type)) return type;
    const Narrowed* n = narrowing_of(e);
    return n ? n->type : type;
}

}  // namespace ethos::check
