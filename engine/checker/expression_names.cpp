// Typing names (locals, symbols, the scenario's), fields, enum members, traits, alias members, indexing and lists.
#include <algorithm>
#include <fmt/format.h>

#include "engine/checker/expressions_impl.hpp"

namespace ethos::check {

// ---------------------------------------------------------------- names

TypeId ExprChecker::name(const ast::Expr& e) {
    const std::string& n = e.name.text;
    auto& locals = c_.locals();
    for (auto it = locals.rbegin(); it != locals.rend(); ++it)
        if (it->name == n) {
            it->used = true;
            bind(e, Binding::Kind::local);
            return it->type;
        }
    if (n == "candidate") {
        if (!cx_.candidate) {
            error("E0380", e.range, "`candidate` is only available where a behaviour is being rated",
                  "use it in a def, a rule, a value's utility or a knowledge-base query");
            return t_.error();
        }
        cx_.used_candidate = true;
        bind(e, Binding::Kind::candidate);
        return t_.behaviour();
    }
    if (n == "step" && (cx_.where == Where::statement)) {
        bind(e, Binding::Kind::step);
        return t_.integer();
    }
    if (auto t = world_name(n, &e)) return *t;
    auto found = c_.lookup_all(cx_.module, n);
    if (found.empty()) {
        error("E0300", e.range, fmt::format("unknown name `{}`", n), unknown_name_help(n));
        return t_.error();
    }
    const std::uint32_t index = found.front();
    Symbol& s = c_.sym(index);
    bind(e, Binding::Kind::symbol, index);
    switch (s.kind) {
        case SymbolKind::input:
        case SymbolKind::definition:
            if (cx_.where != Where::governor) {
                const char* what = s.kind == SymbolKind::input ? "input" : "definition";
                if (cx_.where == Where::constant)
                    error("E0381", e.range,
                          fmt::format("`{}` is a blackboard {}, which has a value only while the governor decides", n, what),
                          "a `const`, a range or a character's trait takes literals and other constants; use `def` for a value computed at each decision");
                else
                    error("E0381", e.range, fmt::format("`{}` is a blackboard {}, available only in the governor half", n, what),
                          cx_.where == Where::function ? "pass it to the function as a parameter" : std::string());
                return t_.error();
            }
            return c_.value_type(index, e.range, cx_);
        case SymbolKind::constant: return c_.value_type(index, e.range, cx_);
        case SymbolKind::behaviour: ++s.uses; return t_.behaviour();
        case SymbolKind::function:
            ++s.uses;
            error("E0383", e.range, fmt::format("`{}` is a function; call it with arguments", n));
            return t_.error();
        case SymbolKind::enumeration:
        case SymbolKind::record:
            ++s.uses;
            error("E0384", e.range, fmt::format("`{}` is a type, not a value", n),
                  s.kind == SymbolKind::enumeration ? fmt::format("name a member, e.g. `{}.{}`", n,
                                                                  c_.out().enums[s.index].members.empty()
                                                                      ? "member"
                                                                      : c_.out().enums[s.index].members[0].name)
                                                    : fmt::format("build one with `{}(field: value, …)`", n));
            return t_.error();
        default:
            error("E0385", e.range, fmt::format("`{}` is {}, which an expression cannot use", n, with_article(s.kind)));
            return t_.error();
    }
}

// What an unknown name probably meant: an enum member written without its enum, a name of a
// module imported `as` an alias, a name of a standard module not imported, or a near spelling.
std::string ExprChecker::unknown_name_help(const std::string& n) {
    for (const Symbol& s : c_.out().symbols)
        if (s.kind == SymbolKind::enumeration && !c_.lookup_all(cx_.module, s.name).empty())
            for (const auto& m : c_.out().enums[s.index].members)
                if (m.name == n) return fmt::format("did you mean `{}.{}`? enum members are written with their enum", s.name, n);
    for (const Symbol& s : c_.out().symbols)
        if (s.kind == SymbolKind::alias && s.module == cx_.module)
            for (const Import& imp : c_.out().program.modules[s.module].imports)
                if (imp.decl == s.decl && !c_.lookup_all(imp.module, n).empty())
                    return fmt::format("`{}` comes from a module imported as `{}`; write `{}.{}`", n, s.name, s.name, n);
    std::vector<std::string> names = c_.visible_names(cx_.module);
    for (const Local& l : c_.locals()) names.push_back(l.name);
    if (cx_.candidate) names.push_back("candidate");
    return check::unknown_name_help(n, names);   // a name of the standard library without its import, or a near spelling
}

// Params, the current agent's variables and agents, in the scenario half.
std::optional<TypeId> ExprChecker::world_name(const std::string& n, const ast::Expr* use) {
    if (!cx_.world) return std::nullopt;
    const ast::Decl& w = *c_.sym(*cx_.world).decl;
    if (cx_.agent && (cx_.where == Where::statement)) {
        const auto& vars = c_.out().agents[*cx_.agent].vars;
        for (std::uint32_t i = 0; i < vars.size(); ++i)
            if (vars[i].name == n) {
                if (use) bind(*use, Binding::Kind::agent_var, *cx_.agent, i);
                return vars[i].type;
            }
    }
    for (std::uint32_t i = 0; i < w.params.size(); ++i)
        if (w.params[i].name.text == n) {
            if (use) bind(*use, Binding::Kind::world_param, i);
            return c_.resolve_type(*w.params[i].type, c_.sym(*cx_.world).module);
        }
    for (std::uint32_t a = 0; a < c_.out().agents.size(); ++a)
        if (c_.out().agents[a].world == *cx_.world && c_.out().agents[a].name == n) {
            if (use) bind(*use, Binding::Kind::agent, a);
            return t_.agent(a);
        }
    return std::nullopt;
}

// ---------------------------------------------------------------- fields, indexing, lists

TypeId ExprChecker::field(const ast::Expr& e) {
    const ast::Expr& base = *e.operands[0];
    const std::string& f = e.name.text;
    if (base.kind == ast::ExprKind::name) {
        const std::string& n = base.name.text;
        const bool local = std::any_of(c_.locals().begin(), c_.locals().end(), [&](const Local& l) { return l.name == n; });
        if (!local && !world_name(n)) {
            auto found = c_.lookup_all(cx_.module, n);
            if (!found.empty()) {
                Symbol& s = c_.sym(found.front());
                if (s.kind == SymbolKind::enumeration) return enum_member(s, e);
                if (s.kind == SymbolKind::traits) return trait(s, e);
                if (s.kind == SymbolKind::alias) return alias_member(s, e);
            }
        }
    }
    const TypeId bt = sub(base);
    if (bad(bt)) return bt;
    const bool optional = t_.is_optional(bt);
    const TypeId inner = t_.strip_optional(bt);
    const TypeInfo& info = t_.info(inner);
    auto wrap = [&](TypeId t) { return optional ? t_.optional(t) : t; };
    if (info.kind == TypeKind::record) {
        const RecordInfo& r = c_.out().records[info.ref];
        std::vector<std::string> names;
        for (const auto& [fname, ftype] : r.fields) {
            if (fname == f) return wrap(ftype);
            names.push_back(fname);
        }
        error("E0376", e.name.range, fmt::format("record `{}` has no field `{}`", r.name, f), did_you_mean(f, names));
        return t_.error();
    }
    if (info.kind == TypeKind::bin) {
        if (f == "index") return wrap(t_.integer());
        if (one_of(f, {"lo", "hi", "mid", "mass"})) return wrap(t_.number());
        error("E0376", e.name.range, fmt::format("a bin has no field `{}`", f),
              did_you_mean(f, {"index", "lo", "hi", "mid", "mass"}).empty() ? "its fields are index, lo, hi, mid and mass"
                                                                              : did_you_mean(f, {"index", "lo", "hi", "mid", "mass"}));
        return t_.error();
    }
    if (info.kind == TypeKind::agent) {
        const AgentInfo& a = c_.out().agents[info.ref];
        std::vector<std::string> names;
        for (std::uint32_t i = 0; i < a.vars.size(); ++i) {
            if (a.vars[i].name == f) {
                bind(e, Binding::Kind::agent_var, info.ref, i);
                return a.vars[i].type;
            }
            names.push_back(a.vars[i].name);
        }
        error("E0376", e.name.range, fmt::format("agent `{}` has no variable `{}`", a.name, f), did_you_mean(f, names));
        return t_.error();
    }
    error("E0377", e.name.range, fmt::format("{} has no fields", name_of(bt)));
    return t_.error();
}

TypeId ExprChecker::enum_member(Symbol& s, const ast::Expr& e) {
    ++s.uses;
    const EnumInfo& info = c_.out().enums[s.index];
    std::vector<std::string> names;
    for (std::uint32_t i = 0; i < info.members.size(); ++i) {
        if (info.members[i].name == e.name.text) {
            bind(e, Binding::Kind::enum_member, s.index, i);
            return s.type;
        }
        names.push_back(info.members[i].name);
    }
    error("E0375", e.name.range, fmt::format("`{}` has no member `{}`", info.name, e.name.text), did_you_mean(e.name.text, names));
    return t_.error();
}

TypeId ExprChecker::trait(Symbol& s, const ast::Expr& e) {
    ++s.uses;
    if (!cx_.traits) {
        error("E0386", e.range, "the character's traits are not available here",
              cx_.where == Where::function ? "pass the trait to the function as a parameter" : std::string());
        return t_.error();
    }
    std::vector<std::string> names;
    for (std::uint32_t i = 0; i < s.decl->fields.size(); ++i) {
        const ast::Field& f = s.decl->fields[i];
        if (f.name.text == e.name.text) {
            cx_.used_traits = true;
            if (!c_.enum_trait_type(f)) cx_.used_numeric_traits = true;
            bind(e, Binding::Kind::trait, i);
            return t_.strip_optional(c_.resolve_type(*f.type, s.module));
        }
        names.push_back(f.name.text);
    }
    error("E0343", e.name.range, fmt::format("there is no trait named `{}`", e.name.text), did_you_mean(e.name.text, names));
    return t_.error();
}

TypeId ExprChecker::alias_member(Symbol& s, const ast::Expr& e) {
    ++s.uses;
    const std::uint32_t saved = cx_.module;
    cx_.module = s.decl ? c_.out().program.modules[saved].imports.empty() ? saved : alias_module(s) : saved;
    ast::Expr probe;   // the member as a plain name, in the aliased module; what it binds is e's
    probe.kind = ast::ExprKind::name;
    probe.id = e.id;
    probe.name = e.name;
    probe.range = e.range;
    const TypeId t = name(probe);
    cx_.module = saved;
    return t;
}

std::uint32_t ExprChecker::alias_module(const Symbol& s) const {
    for (const Import& imp : c_.out().program.modules[s.module].imports)
        if (imp.decl == s.decl) return imp.module;
    return s.module;
}

TypeId ExprChecker::index(const ast::Expr& e) {
    const TypeId bt = sub(*e.operands[0]);
    want(*e.operands[1], t_.integer(), "an index");
    if (bad(bt)) return bt;
    if (t_.kind(bt) != TypeKind::list) {
        error("E0378", e.operands[0]->range, fmt::format("only lists can be indexed, not {}", name_of(bt)));
        return t_.error();
    }
    return t_.info(bt).element;
}

TypeId ExprChecker::list(const ast::Expr& e) {
    TypeId element = t_.none();
    bool first = true;
    for (const auto& item : e.operands) {
        const TypeId t = sub(*item);
        element = first ? t : join_or_report(element, t, item->range, "elements of the list");
        first = false;
    }
    return t_.list(element);
}

}  // namespace ethos::check
