// How large a program's evaluation graph will be. The compiler inlines a function's body at every
// call (compiler/compiler.cpp), so a chain of functions each calling the previous one twice doubles
// the graph at every link: sixty links check in a blink and would never compile. The size of every
// function with its calls expanded is computed here once (memoised, so the count itself stays
// linear), and a program past max_graph_nodes is refused when it is checked (E0334), at the
// declaration that passes the limit, naming the function that weighs most in it.
#include <fmt/format.h>

#include <algorithm>

#include "engine/checker/checker_impl.hpp"

namespace ethos::check {

namespace {

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) { return std::min(a + b, max_graph_nodes + 1); }

}  // namespace

// The nodes of `e` with every function call in it expanded; `heaviest` learns the function whose
// calls weigh most.
std::uint64_t Checker::expanded_size(const ast::Expr& e, Heaviest& heaviest) {
    std::uint64_t n = 1;
    if (e.kind == ast::ExprKind::call) {   // the checker binds a call of a fn to the fn
        const Binding* b = p_.binding(e);
        if (b && b->kind == Binding::Kind::symbol && sym(b->a).kind == SymbolKind::function) {
            const std::uint32_t fn = b->a;
            const std::uint64_t size = function_size(fn);
            if (size > heaviest.size) heaviest = {fn, size};
            n = saturating_add(n, size);
        }
    }
    auto add = [&](const ast::ExprPtr& sub) {
        if (sub) n = saturating_add(n, expanded_size(*sub, heaviest));
    };
    for (const ast::ExprPtr& sub : e.operands) add(sub);
    add(e.where);
    for (const ast::Arg& a : e.args) add(a.value);
    for (const ast::Arm& a : e.arms) add(a.value);
    for (const ast::StringPart& p : e.parts) add(p.expr);
    return n;
}

std::uint64_t Checker::function_size(std::uint32_t fn) {
    if (auto it = function_sizes_.find(fn); it != function_sizes_.end()) return it->second;
    function_sizes_[fn] = 0;   // a cycle (reported elsewhere) adds nothing
    Heaviest ignored;
    const std::uint64_t size = sym(fn).decl && sym(fn).decl->value ? expanded_size(*sym(fn).decl->value, ignored) : 0;
    return function_sizes_[fn] = size;
}

std::uint64_t Checker::statements_size(const std::vector<ast::StmtPtr>& body, Heaviest& heaviest) {
    std::uint64_t n = 0;
    for (const ast::StmtPtr& s : body) {
        if (!s) continue;
        n = saturating_add(n, 1);
        if (s->value) n = saturating_add(n, expanded_size(*s->value, heaviest));
        for (const ast::Branch& b : s->branches) {
            if (b.condition) n = saturating_add(n, expanded_size(*b.condition, heaviest));
            n = saturating_add(n, statements_size(b.body, heaviest));
        }
        n = saturating_add(n, statements_size(s->body, heaviest));
    }
    return n;
}

void Checker::check_expansion() {
    std::uint64_t total = 0;
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        const Symbol& s = sym(i);
        if (!s.decl || s.kind == SymbolKind::function) continue;   // a function counts where it is called
        const ast::Decl& d = *s.decl;
        Heaviest heaviest;
        std::uint64_t n = 0;
        auto add = [&](const ast::ExprPtr& e) {
            if (e) n = saturating_add(n, expanded_size(*e, heaviest));
        };
        add(d.value);
        for (const ast::Property& p : d.properties) add(p.value);
        for (const ast::Feature& f : d.features) {
            add(f.query);
            for (const ast::Arg& a : f.transform_args) add(a.value);
        }
        for (const ast::ExprPtr& e : d.param_defaults) add(e);
        add(d.steps);
        for (const ast::Agent& a : d.agents)
            for (const ast::Handler& h : a.handlers) n = saturating_add(n, statements_size(h.body, heaviest));
        for (const ast::ScenarioItem& item : d.items) add(item.value);
        total = saturating_add(total, n);
        if (total <= max_graph_nodes) continue;
        const std::string why = heaviest.size > 0 ? fmt::format("; a call of `{}` alone expands to {}{} nodes", sym(heaviest.fn).name,
                                                                heaviest.size > max_graph_nodes ? "more than " : "",
                                                                std::min(heaviest.size, max_graph_nodes))
                                                  : "";
        diags_.error("E0334", s.range,
                     fmt::format("the program's graph would have more than {} nodes here, every call of a function being expanded{}",
                                 max_graph_nodes, why),
                     "a function is inlined at each of its calls: compute what is shared once, in a `def`, and call it less often");
        return;
    }
}

}  // namespace ethos::check
