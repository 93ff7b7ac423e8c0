// Typing expressions: names, operators, `if`/`let`/`match`, fields, calls of built-in and user
// functions, record construction and reductions over bins.
#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "engine/builtins/registry.hpp"
#include "engine/checker/checker_impl.hpp"
#include "grammar/formatter.hpp"

namespace ethos::check {
namespace {

bool one_of(const std::string& s, std::initializer_list<const char*> xs) {
    return std::any_of(xs.begin(), xs.end(), [&](const char* x) { return s == x; });
}

const std::vector<std::string>& rounding_modes() {
    static const std::vector<std::string> modes{"half_even", "half_even_scaled", "half_up", "half_away", "toward_zero",
                                                "floor", "ceil"};
    return modes;
}

// The names a call may use without declaring them: the built-ins (engine/builtins) and the
// scenario interpreter's host functions.
const std::vector<std::string>& builtin_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const builtins::Builtin& b : builtins::all())
            if (b.callable) out.emplace_back(b.name);
        for (const char* host : {"receive", "send", "note", "decide", "executed", "recommended", "timeline", "behaviour_id"})
            out.emplace_back(host);
        return out;
    }();
    return names;
}

const std::vector<std::string>& reducers() {
    static const std::vector<std::string> names{"sum", "max", "min", "argmax", "argmin", "count", "any", "all", "map"};
    return names;
}

}  // namespace

class ExprChecker {
public:
    ExprChecker(Checker& c, Context& cx) : c_(c), cx_(cx), t_(c.types()) {}

    TypeId run(const ast::Expr& e) {
        const TypeId t = check(e);
        c_.out().expr_types[&e] = t;
        return t;
    }

private:
    Checker& c_;
    Context& cx_;
    TypeTable& t_;

    TypeId sub(const ast::Expr& e) { return c_.expr(e, cx_); }

    void bind(const ast::Expr& e, Binding::Kind kind, std::uint32_t a = 0, std::uint32_t b = 0) {
        c_.out().bindings[&e] = Binding{kind, a, b};
    }

    Diagnostic& error(const char* code, Range r, std::string msg, std::string help = {}) {
        return c_.diags().error(code, r, std::move(msg), std::move(help));
    }

    std::string name_of(TypeId t) const { return c_.type_name(t); }
    bool bad(TypeId t) const { return t_.kind(t) == TypeKind::error; }

    TypeId want(const ast::Expr& e, TypeId type, const char* what) { return c_.expect_type(e, cx_, type, what); }

    TypeId numeric(const ast::Expr& e, const char* what) { return operand_numeric(e, sub(e), what, false); }

    // `t` is the type of `e`, already checked; a threshold is let through when `threshold_ok`.
    TypeId operand_numeric(const ast::Expr& e, TypeId t, const char* what, bool threshold_ok) {
        if (bad(t) || threshold_ok) return t;
        if (!t_.is_numeric(t)) {
            error("E0371", e.range, fmt::format("{} must be a number, but this is {}", what, name_of(t)),
                  t_.kind(t) == TypeKind::threshold ? "a threshold can only be compared with a number, e.g. `v.utility >= v.positive`"
                  : t_.is_optional(t) && t_.is_numeric(t_.strip_optional(t))
                      ? "it may be `none`: supply a default with `?? 0`"
                      : std::string());
            return t_.error();
        }
        return t;
    }

    // ------------------------------------------------ names

    TypeId name(const ast::Expr& e) {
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
    // module imported `as` an alias, or a near spelling.
    std::string unknown_name_help(const std::string& n) {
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
        return did_you_mean(n, names);
    }

    // Params, the current agent's variables and agents, in the scenario half.
    std::optional<TypeId> world_name(const std::string& n, const ast::Expr* use = nullptr) {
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

    // ------------------------------------------------ operators

    TypeId unary(const ast::Expr& e) {
        if (e.op == "not") return want(*e.operands[0], t_.boolean(), "the operand of `not`");
        return numeric(*e.operands[0], "the operand of `-`");
    }

    bool comparable(TypeId a, TypeId b) const {
        if (bad(a) || bad(b) || a == b) return true;
        if (t_.is_numeric(t_.strip_optional(a)) && t_.is_numeric(t_.strip_optional(b))) return true;
        if (t_.kind(a) == TypeKind::none) return t_.is_optional(b);
        if (t_.kind(b) == TypeKind::none) return t_.is_optional(a);
        return t_.strip_optional(a) == t_.strip_optional(b);
    }

    TypeId binary(const ast::Expr& e) {
        const std::string& op = e.op;
        const ast::Expr& l = *e.operands[0];
        const ast::Expr& r = *e.operands[1];
        if (op == "and" || op == "or") {
            want(l, t_.boolean(), fmt::format("the left operand of `{}`", op).c_str());
            want(r, t_.boolean(), fmt::format("the right operand of `{}`", op).c_str());
            return t_.boolean();
        }
        if (op == "??") {
            const TypeId a = sub(l), b = sub(r);
            if (bad(a) || bad(b)) return t_.error();
            if (a == t_.none()) {
                error("E0372", l.range, "the left side of `??` is always `none`", "write the fallback alone");
                return b;
            }
            if (!t_.is_optional(a)) {
                error("E0372", l.range, fmt::format("the left side of `??` is {}, which is never `none`", name_of(a)));
                return a;
            }
            const TypeId inner = t_.info(a).element;
            if (!t_.assignable(b, inner) && !t_.assignable(b, a)) {
                error("E0373", r.range, fmt::format("the fallback is {}, but the value is {}", name_of(b), name_of(inner)));
                return t_.error();
            }
            return t_.is_optional(b) ? a : t_.join(inner, b);
        }
        if (op == "==" || op == "!=") {
            const TypeId a = sub(l), b = sub(r);
            if (!comparable(a, b)) {
                error("E0374", e.range, fmt::format("cannot compare {} with {}", name_of(a), name_of(b)));
            }
            return t_.boolean();
        }
        if (one_of(op, {"<", "<=", ">", ">="})) {
            // A threshold is compared with a number and with nothing else: the comparisons an
            // evaluator makes are then all the character can change, which the analysis relies on.
            const TypeId a = sub(l);
            const bool ta = t_.kind(a) == TypeKind::threshold;
            operand_numeric(l, a, fmt::format("the left operand of `{}`", op).c_str(), ta);
            const TypeId b = sub(r);
            const bool tb = t_.kind(b) == TypeKind::threshold;
            operand_numeric(r, b, fmt::format("the right operand of `{}`", op).c_str(), tb);
            if (ta && tb) error("E0374", e.range, "cannot compare a threshold with a threshold; compare a number with one");
            return t_.boolean();
        }
        // + - * / %
        if (op == "+") {
            const TypeId a = sub(l);
            if (t_.kind(a) == TypeKind::string) {
                want(r, t_.string(), "the right operand of `+` on strings");
                return t_.string();
            }
            if (bad(a)) {
                sub(r);
                return a;
            }
            if (!t_.is_numeric(a)) {
                error("E0371", l.range, fmt::format("the left operand of `+` must be a number, but this is {}", name_of(a)),
                      t_.is_optional(a) && t_.is_numeric(t_.strip_optional(a)) ? "it may be `none`: supply a default with `?? 0`"
                                                                               : std::string());
                sub(r);
                return t_.error();
            }
            const TypeId b = numeric(r, "the right operand of `+`");
            return bad(b) ? b : (a == t_.integer() && b == t_.integer() ? t_.integer() : t_.number());
        }
        const TypeId a = numeric(l, fmt::format("the left operand of `{}`", op).c_str());
        const TypeId b = numeric(r, fmt::format("the right operand of `{}`", op).c_str());
        if (bad(a) || bad(b)) return t_.error();
        if (op == "/") return t_.number();
        return a == t_.integer() && b == t_.integer() ? t_.integer() : t_.number();
    }

    // ------------------------------------------------ if, let, match

    TypeId join_or_report(TypeId a, TypeId b, Range r, const char* what) {
        const TypeId j = t_.join(a, b);
        if (bad(j) && !bad(a) && !bad(b))
            error("E0370", r, fmt::format("the {} have different types: {} and {}", what, name_of(a), name_of(b)));
        return j;
    }

    TypeId conditional(const ast::Expr& e) {
        want(*e.operands[0], t_.boolean(), "the condition of `if`");
        const TypeId a = sub(*e.operands[1]), b = sub(*e.operands[2]);
        return join_or_report(a, b, e.range, "branches of `if`");
    }

    TypeId let(const ast::Expr& e) {
        const TypeId v = sub(*e.operands[0]);
        c_.locals().push_back({e.name.text, v, e.name.range, false, false});
        const TypeId body = sub(*e.operands[1]);
        if (!c_.locals().back().used && !e.name.text.starts_with("_"))
            c_.diags().warning("W0002", e.name.range, fmt::format("`{}` is never used", e.name.text));
        c_.locals().pop_back();
        return body;
    }

    TypeId match(const ast::Expr& e) {
        const TypeId subject = sub(*e.operands[0]);
        const TypeId base = t_.strip_optional(subject);
        const TypeKind bk = t_.kind(base);
        std::set<std::string> covered;
        bool wildcard = false, none_covered = false;
        TypeId result = t_.error();
        bool first = true;
        for (const ast::Arm& arm : e.arms) {
            for (const ast::Pattern& p : arm.patterns) {
                if (wildcard)
                    c_.diags().warning("W0003", p.range, "this pattern can never match: an earlier `_` matches everything");
                switch (p.kind) {
                    case ast::PatternKind::wildcard: wildcard = true; break;
                    case ast::PatternKind::none:
                        if (!bad(subject) && !t_.is_optional(subject))
                            error("E0390", p.range, fmt::format("`none` cannot match {}", with_article(name_of(subject))));
                        none_covered = true;
                        break;
                    case ast::PatternKind::literal: {
                        const TypeId lt = c_.expr(*p.literal, cx_);
                        if (!bad(base) && !t_.assignable(lt, base) && !(t_.is_numeric(lt) && t_.is_numeric(base)))
                            error("E0391", p.range, fmt::format("{} pattern cannot match {}", with_article(name_of(lt)), with_article(name_of(subject))));
                        break;
                    }
                    case ast::PatternKind::path: pattern_path(p, base, covered); break;
                }
            }
            const TypeId v = sub(*arm.value);
            result = first ? v : join_or_report(result, v, arm.value->range, "arms of `match`");
            first = false;
        }
        if (e.arms.empty()) error("E0392", e.range, "`match` needs at least one arm");
        if (!wildcard && !bad(base)) {
            std::vector<std::string> missing;
            if (bk == TypeKind::enumeration) {
                for (const auto& m : c_.out().enums[t_.info(base).ref].members)
                    if (!covered.contains(m.name)) missing.push_back(c_.out().enums[t_.info(base).ref].name + "." + m.name);
            } else if (bk == TypeKind::behaviour) {
                for (const Symbol& s : c_.out().symbols)
                    if (s.kind == SymbolKind::behaviour && !c_.lookup_all(cx_.module, s.name).empty() && !covered.contains(s.name))
                        missing.push_back(s.name);
            } else {
                error("E0393", e.range, fmt::format("a `match` over {} needs a final `_ => …` arm", name_of(base)));
                return result;
            }
            if (t_.is_optional(subject) && !none_covered) missing.insert(missing.begin(), "none");
            if (!missing.empty())
                error("E0393", e.range,
                      fmt::format("`match` does not cover {}{}", bk == TypeKind::behaviour ? "the behaviours " : "",
                                  fmt::join(missing, ", ")),
                      "add the missing arms or a final `_ => …` arm");
        }
        return result;
    }

    void pattern_path(const ast::Pattern& p, TypeId base, std::set<std::string>& covered) {
        const TypeKind bk = t_.kind(base);
        if (bk == TypeKind::error) return;
        if (bk == TypeKind::enumeration && p.path.size() == 2) {
            const EnumInfo& info = c_.out().enums[t_.info(base).ref];
            if (p.path[0].text != info.name) {
                error("E0394", p.path[0].range, fmt::format("this pattern is not a member of `{}`", info.name));
                return;
            }
            std::vector<std::string> names;
            for (const auto& m : info.members) names.push_back(m.name);
            if (std::find(names.begin(), names.end(), p.path[1].text) == names.end()) {
                error("E0375", p.path[1].range, fmt::format("`{}` has no member `{}`", info.name, p.path[1].text),
                      did_you_mean(p.path[1].text, names));
                return;
            }
            const auto member = static_cast<std::uint32_t>(std::find(names.begin(), names.end(), p.path[1].text) - names.begin());
            c_.out().pattern_bindings[&p] = Binding{Binding::Kind::enum_member, t_.info(base).ref, member};
            if (!covered.insert(p.path[1].text).second)
                c_.diags().warning("W0003", p.range, fmt::format("`{}` is matched twice; this arm is never used", p.path[1].text));
            return;
        }
        if (bk == TypeKind::behaviour && p.path.size() == 1) {
            auto found = c_.lookup_all(cx_.module, p.path[0].text);
            auto it = std::find_if(found.begin(), found.end(), [&](std::uint32_t i) { return c_.sym(i).kind == SymbolKind::behaviour; });
            if (it == found.end()) {
                std::vector<std::string> names;
                for (const Symbol& s : c_.out().symbols)
                    if (s.kind == SymbolKind::behaviour) names.push_back(s.name);
                error("E0345", p.range, fmt::format("`{}` is not a behaviour", p.path[0].text), did_you_mean(p.path[0].text, names));
                return;
            }
            ++c_.sym(*it).uses;
            c_.out().pattern_bindings[&p] = Binding{Binding::Kind::symbol, *it, 0};
            if (!covered.insert(p.path[0].text).second)
                c_.diags().warning("W0003", p.range, fmt::format("`{}` is matched twice; this arm is never used", p.path[0].text));
            return;
        }
        std::string shown;
        for (const auto& n : p.path) shown += (shown.empty() ? "" : ".") + n.text;
        error("E0391", p.range, fmt::format("the pattern `{}` cannot match {}", shown, with_article(name_of(base))));
    }

    // ------------------------------------------------ fields, indexing, lists

    TypeId field(const ast::Expr& e) {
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

    TypeId enum_member(Symbol& s, const ast::Expr& e) {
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

    TypeId trait(Symbol& s, const ast::Expr& e) {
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
                bind(e, Binding::Kind::trait, i);
                return t_.strip_optional(c_.resolve_type(*f.type, s.module));
            }
            names.push_back(f.name.text);
        }
        error("E0343", e.name.range, fmt::format("there is no trait named `{}`", e.name.text), did_you_mean(e.name.text, names));
        return t_.error();
    }

    TypeId alias_member(Symbol& s, const ast::Expr& e) {
        ++s.uses;
        const std::uint32_t saved = cx_.module;
        cx_.module = s.decl ? c_.out().program.modules[saved].imports.empty() ? saved : alias_module(s) : saved;
        ast::Expr probe;
        probe.kind = ast::ExprKind::name;
        probe.name = e.name;
        probe.range = e.range;
        const TypeId t = name(probe);
        cx_.module = saved;
        if (auto it = c_.out().bindings.find(&probe); it != c_.out().bindings.end()) {
            c_.out().bindings[&e] = it->second;
            c_.out().bindings.erase(it);
        }
        return t;
    }

    std::uint32_t alias_module(const Symbol& s) const {
        for (const Import& imp : c_.out().program.modules[s.module].imports)
            if (imp.decl == s.decl) return imp.module;
        return s.module;
    }

    TypeId index(const ast::Expr& e) {
        const TypeId bt = sub(*e.operands[0]);
        want(*e.operands[1], t_.integer(), "an index");
        if (bad(bt)) return bt;
        if (t_.kind(bt) != TypeKind::list) {
            error("E0378", e.operands[0]->range, fmt::format("only lists can be indexed, not {}", name_of(bt)));
            return t_.error();
        }
        return t_.info(bt).element;
    }

    TypeId list(const ast::Expr& e) {
        TypeId element = t_.none();
        bool first = true;
        for (const auto& item : e.operands) {
            const TypeId t = sub(*item);
            element = first ? t : join_or_report(element, t, item->range, "elements of the list");
            first = false;
        }
        return t_.list(element);
    }

    // ------------------------------------------------ calls

    bool positional(const ast::Expr& e, std::size_t n, const std::string& fname) {
        for (const ast::Arg& a : e.args)
            if (a.label) {
                error("E0395", a.label->range, fmt::format("`{}` takes no named arguments", fname));
                return false;
            }
        if (e.args.size() != n) {
            error("E0396", e.range, fmt::format("`{}` takes {} argument{}, but {} {} given", fname, n, n == 1 ? "" : "s",
                                                e.args.size(), e.args.size() == 1 ? "was" : "were"));
            for (const ast::Arg& a : e.args) sub(*a.value);
            return false;
        }
        return true;
    }

    // Named arguments exactly as listed; returns the value of each in order (null when missing).
    std::vector<const ast::Expr*> named(const ast::Expr& e, const std::string& fname, const std::vector<std::string>& params,
                                        std::size_t required, const char* noun = "parameter") {
        std::vector<const ast::Expr*> out(params.size(), nullptr);
        std::size_t next_positional = 0;
        bool misspelt = false;  // a wrong label explains a missing argument; say it once
        for (const ast::Arg& a : e.args) {
            std::size_t slot = params.size();
            if (a.label) {
                auto it = std::find(params.begin(), params.end(), a.label->text);
                if (it == params.end()) {
                    misspelt = true;
                    error("E0397", a.label->range,
                          std::string(noun) == "input" ? fmt::format("there is no blackboard input `{}`", a.label->text)
                                                       : fmt::format("`{}` has no {} `{}`", fname, noun, a.label->text),
                          did_you_mean(a.label->text, params).empty() ? fmt::format("its parameters are {}", fmt::join(params, ", "))
                                                                        : did_you_mean(a.label->text, params));
                    sub(*a.value);
                    continue;
                }
                slot = static_cast<std::size_t>(it - params.begin());
            } else {
                slot = next_positional++;
                if (slot >= params.size()) {
                    error("E0396", a.value->range, fmt::format("too many arguments for `{}`", fname));
                    continue;
                }
            }
            if (out[slot]) {
                error("E0398", a.value->range, fmt::format("`{}` is given twice", params[slot]));
                continue;
            }
            out[slot] = a.value.get();
        }
        if (!misspelt)
            for (std::size_t i = 0; i < required; ++i)
                if (!out[i]) error("E0399", e.range, fmt::format("`{}` needs its `{}` argument", fname, params[i]));
        return out;
    }

    TypeId call(const ast::Expr& e) {
        const ast::Expr& callee = *e.operands[0];
        if (callee.kind != ast::ExprKind::name) {
            error("E0400", callee.range, "only named functions can be called");
            return t_.error();
        }
        const std::string& f = callee.name.text;
        auto found = c_.lookup_all(cx_.module, f);
        if (!found.empty()) {
            Symbol& s = c_.sym(found.front());
            if (s.kind == SymbolKind::function || s.kind == SymbolKind::record) bind(e, Binding::Kind::symbol, found.front());
            if (s.kind == SymbolKind::function) return user_call(found.front(), e);
            if (s.kind == SymbolKind::record) return construct(s, e);
        }
        if (std::find(builtin_names().begin(), builtin_names().end(), f) != builtin_names().end()) return builtin(f, e);
        std::vector<std::string> names = builtin_names();
        for (const Symbol& s : c_.out().symbols)
            if ((s.kind == SymbolKind::function || s.kind == SymbolKind::record) && !c_.lookup_all(cx_.module, s.name).empty())
                names.push_back(s.name);
        if (std::find(reducers().begin(), reducers().end(), f) != reducers().end()) {
            error("E0401", e.range, fmt::format("`{}` is a reduction: write `{}(x in list: expression)`", f, f));
            return t_.error();
        }
        error("E0402", callee.range,
              found.empty() ? fmt::format("unknown function `{}`", f) : fmt::format("`{}` is {}, not a function", f, with_article(c_.sym(found.front()).kind)),
              did_you_mean(f, names));
        for (const ast::Arg& a : e.args) sub(*a.value);
        return t_.error();
    }

    TypeId user_call(std::uint32_t index, const ast::Expr& e) {
        const TypeId ret = c_.value_type(index, e.range, cx_);
        const Symbol& s = c_.sym(index);
        const ast::Decl& d = *s.decl;
        std::vector<std::string> params;
        for (const ast::Field& f : d.fields) params.push_back(f.name.text);
        auto args = named(e, s.name, params, params.size());
        for (std::size_t i = 0; i < args.size(); ++i)
            if (args[i]) want(*args[i], c_.resolve_type(*d.fields[i].type, s.module), fmt::format("argument `{}`", params[i]).c_str());
        return ret;
    }

    TypeId construct(Symbol& s, const ast::Expr& e) {
        ++s.uses;
        const RecordInfo& r = c_.out().records[s.index];
        std::vector<std::string> fields;
        for (const auto& [n, t] : r.fields) fields.push_back(n);
        for (const ast::Arg& a : e.args)
            if (!a.label) {
                error("E0403", a.value->range, fmt::format("record fields are given by name, e.g. `{}({}: …)`", r.name,
                                                           fields.empty() ? "field" : fields[0]));
                return t_.error();
            }
        auto args = named(e, r.name, fields, fields.size());
        for (std::size_t i = 0; i < args.size(); ++i)
            if (args[i]) want(*args[i], r.fields[i].second, fmt::format("field `{}`", fields[i]).c_str());
        return s.type;
    }

    // A call of a built-in, typed by its entry's rule.
    TypeId builtin(const std::string& f, const ast::Expr& e) {
        const auto index = builtins::find(f);
        if (!index) return scenario_builtin(f, e);
        const builtins::Builtin& b = builtins::at(*index);
        switch (b.typing) {
            case builtins::Typing::numbers_to_number:
            case builtins::Typing::numbers_to_int:
            case builtins::Typing::numbers_to_bool:
            case builtins::Typing::numbers_keep_kind: return numbers(b, e);
            default: return own_rule(b, e);
        }
    }

    // Each argument a number, named in a diagnostic by its parameter's `what` (every argument of
    // min and max by the first's).
    TypeId numbers(const builtins::Builtin& b, const ast::Expr& e) {
        const std::string f(b.name);
        const TypeId result = b.typing == builtins::Typing::numbers_to_int    ? t_.integer()
                              : b.typing == builtins::Typing::numbers_to_bool ? t_.boolean()
                                                                              : t_.number();
        const bool keep_kind = b.typing == builtins::Typing::numbers_keep_kind;
        if (b.arity == builtins::Arity::two_or_more) {
            if (e.args.size() < 2) {
                error("E0396", e.range, fmt::format("`{}` takes two or more numbers", f),
                      fmt::format("over a list or distribution, write `{}(x in xs: x)`", f));
                return t_.error();
            }
            bool all_int = true;
            for (const ast::Arg& a : e.args) all_int &= numeric(*a.value, std::string(b.params[0].what).c_str()) == t_.integer();
            return keep_kind && all_int ? t_.integer() : result;
        }
        if (!positional(e, b.param_count(), f)) return result;
        bool all_int = true, any_bad = false;
        for (std::size_t i = 0; i < e.args.size(); ++i) {
            const TypeId t = numeric(*e.args[i].value, std::string(b.params[i].what).c_str());
            all_int &= t == t_.integer();
            any_bad |= bad(t);
        }
        if (!keep_kind) return result;
        if (any_bad) return t_.error();
        return all_int ? t_.integer() : t_.number();
    }

    // The built-ins whose typing is their own (builtins::Typing other than numbers_*).
    TypeId own_rule(const builtins::Builtin& b, const ast::Expr& e) {
        using builtins::Typing;
        const std::string f(b.name);
        const auto& args = e.args;
        if (b.typing == Typing::rounding) {
            if (!positional(e, 3, f)) return t_.number();
            numeric(*args[0].value, "the value to round");
            want(*args[1].value, t_.integer(), "the number of digits");
            const ast::Expr& mode = *args[2].value;
            if (mode.kind != ast::ExprKind::name ||
                std::find(rounding_modes().begin(), rounding_modes().end(), mode.name.text) == rounding_modes().end()) {
                const std::string help = mode.kind == ast::ExprKind::name ? did_you_mean(mode.name.text, rounding_modes()) : "";
                error("E0404", mode.range, "expected a rounding mode",
                      help.empty() ? fmt::format("the modes are {}", fmt::join(rounding_modes(), ", ")) : help);
            }
            return t_.number();
        }
        if (b.typing == Typing::enum_code || b.typing == Typing::enum_text) {
            if (!positional(e, 1, f)) return t_.error();
            const TypeId t = t_.strip_optional(sub(*args[0].value));
            const bool ok = t_.kind(t) == TypeKind::enumeration || (f != "code" && t_.kind(t) == TypeKind::behaviour);
            if (!bad(t) && !ok)
                error("E0405", args[0].value->range, fmt::format("`{}` takes an enum value{}, not {}", f, f == "code" ? "" : " or a behaviour", name_of(t)));
            return f == "code" ? t_.integer() : t_.string();
        }
        if (b.typing == Typing::length) {
            if (!positional(e, 1, f)) return t_.integer();
            const TypeId t = sub(*args[0].value);
            if (!bad(t) && t_.kind(t) != TypeKind::list && t_.kind(t) != TypeKind::string)
                error("E0405", args[0].value->range, fmt::format("`len` takes a list or a string, not {}", name_of(t)));
            return t_.integer();
        }
        if (b.typing == Typing::membership) {
            if (!positional(e, 2, f)) return t_.boolean();
            const TypeId l = sub(*args[0].value);
            const TypeId x = sub(*args[1].value);
            if (!bad(l) && t_.kind(l) != TypeKind::list)
                error("E0405", args[0].value->range, fmt::format("`contains` looks in a list, not in {}", name_of(l)));
            else if (!bad(l) && !comparable(t_.info(l).element, x))
                error("E0374", args[1].value->range, fmt::format("a list<{}> cannot contain {}", name_of(t_.info(l).element), name_of(x)));
            return t_.boolean();
        }
        if (b.typing == Typing::first_element) {
            if (!positional(e, 1, f)) return t_.error();
            const TypeId l = sub(*args[0].value);
            if (bad(l)) return l;
            if (t_.kind(l) != TypeKind::list) {
                error("E0405", args[0].value->range, fmt::format("`first` takes a list, not {}", name_of(l)));
                return t_.error();
            }
            return t_.optional(t_.info(l).element);
        }
        if (b.typing == Typing::list_text) {
            if (!positional(e, 1, f)) return t_.string();
            const TypeId l = sub(*args[0].value);
            if (!bad(l) && t_.kind(l) != TypeKind::list)
                error("E0405", args[0].value->range, fmt::format("`pylist` takes a list, not {}", name_of(l)));
            return t_.string();
        }
        if (b.typing == Typing::joined) {
            if (!positional(e, 2, f)) return t_.string();
            const TypeId l = sub(*args[0].value);
            if (!bad(l) && t_.kind(l) != TypeKind::list)
                error("E0405", args[0].value->range, fmt::format("`join` takes a list, not {}", name_of(l)));
            want(*args[1].value, t_.string(), "the separator");
            return t_.string();
        }
        std::vector<std::string> params;
        for (std::size_t i = 0; i < b.param_count(); ++i) params.emplace_back(b.params[i].name);
        if (b.typing == Typing::distribution) {
            auto got = named(e, f, params, b.required);
            for (std::size_t i = 0; i < got.size(); ++i)
                if (got[i]) numeric(*got[i], std::string(b.params[i].what).c_str());
            return t_.continuous();
        }
        if (b.typing == Typing::discretise) {
            auto got = named(e, f, params, b.required);
            if (got[0]) want(*got[0], t_.continuous(), "the distribution to discretise");
            for (std::size_t i = 1; i < 4; ++i)
                if (got[i]) {
                    numeric(*got[i], "a bin bound");
                    if (!c_.constant_number(*got[i], cx_.module))
                        error("E0406", got[i]->range, "the bins of a distribution must have constant bounds and width");
                }
            if (got[1] && got[2] && got[3]) {
                auto lo = c_.constant_number(*got[1], cx_.module), hi = c_.constant_number(*got[2], cx_.module),
                     w = c_.constant_number(*got[3], cx_.module);
                if (lo && hi && w) {
                    if (!(*hi > *lo)) error("E0407", got[2]->range, "`to` must be greater than `from`");
                    else if (!(*w > 0)) error("E0407", got[3]->range, "`width` must be positive");
                    else if ((*hi - *lo) / *w > 100000) error("E0407", got[3]->range, "a distribution may have at most 100000 bins");
                }
            }
            if (got[4] && (got[4]->kind != ast::ExprKind::name || !one_of(got[4]->name.text, {"mass", "density"})))
                error("E0408", got[4]->range, "`by` is `mass` (a CDF difference) or `density` (density × width)");
            return t_.dist();
        }
        return t_.error();   // Typing::interpolation: no call names it
    }

    TypeId scenario_builtin(const std::string& f, const ast::Expr& e) {
        const bool in_statement = cx_.where == Where::statement;
        const bool in_expect = cx_.where == Where::expectation;
        if (one_of(f, {"receive", "send", "note", "decide"}) && !in_statement) {
            error("E0409", e.range, fmt::format("`{}` can only be called in an agent's handler", f));
            return t_.error();
        }
        if (one_of(f, {"executed", "recommended", "timeline", "behaviour_id"}) && !in_expect) {
            error("E0409", e.range, fmt::format("`{}` describes a finished run; use it in a scenario's `expect`", f));
            return t_.error();
        }
        const auto& args = e.args;
        if (f == "receive") {
            positional(e, 0, f);
            const TypeId r = c_.out().agents[*cx_.agent].receives;
            if (r == t_.unit()) {
                error("E0410", e.range, fmt::format("agent `{}` receives nothing; declare `receives T`", c_.out().agents[*cx_.agent].name));
                return t_.error();
            }
            return t_.list(r);
        }
        if (f == "send") {
            if (!positional(e, 2, f)) return t_.unit();
            const TypeId to = sub(*args[0].value);
            if (bad(to)) {
                sub(*args[1].value);
                return t_.unit();
            }
            if (t_.kind(to) != TypeKind::agent) {
                error("E0411", args[0].value->range, fmt::format("messages are sent to an agent, not to {}", name_of(to)));
                return t_.unit();
            }
            const AgentInfo& a = c_.out().agents[t_.info(to).ref];
            if (a.receives == t_.unit()) {
                error("E0410", args[0].value->range, fmt::format("agent `{}` receives nothing; declare `receives T`", a.name));
                return t_.unit();
            }
            want(*args[1].value, a.receives, fmt::format("a message to `{}`", a.name).c_str());
            return t_.unit();
        }
        if (f == "note") {
            if (positional(e, 1, f)) want(*args[0].value, t_.string(), "a note");
            return t_.unit();
        }
        if (f == "decide") return decide(e);
        if (f == "executed") {
            if (positional(e, 1, f)) want(*args[0].value, t_.integer(), "a step");
            return t_.optional(t_.behaviour());
        }
        if (f == "recommended") {
            if (positional(e, 1, f)) want(*args[0].value, t_.integer(), "a step");
            return t_.list(t_.behaviour());
        }
        if (f == "timeline") {
            positional(e, 0, f);
            return t_.string();
        }
        return behaviour_id(e);
    }

    // `behaviour_id()` matches the run against the one catalogue visible here, `behaviour_id(c)`
    // against catalogue `c`; the call is bound to the catalogue's symbol.
    TypeId behaviour_id(const ast::Expr& e) {
        const TypeId result = t_.optional(t_.integer());
        for (const ast::Arg& a : e.args)
            if (a.label) {
                error("E0395", a.label->range, "`behaviour_id` takes no named arguments");
                return result;
            }
        auto catalogues_in = [&](std::uint32_t module) {
            std::vector<std::uint32_t> out;
            for (std::uint32_t i = 0; i < c_.out().symbols.size(); ++i) {
                if (c_.sym(i).kind != SymbolKind::catalogue) continue;
                const auto found = c_.lookup_all(module, c_.sym(i).name);
                if (std::find(found.begin(), found.end(), i) != found.end()) out.push_back(i);
            }
            return out;
        };
        if (e.args.size() > 1) {
            error("E0396", e.range, fmt::format("`behaviour_id` takes at most one argument, the catalogue, but {} were given", e.args.size()));
            return result;
        }
        if (e.args.size() == 1) {
            const ast::Expr& arg = *e.args[0].value;
            std::uint32_t module = cx_.module;
            const ast::Name* n = arg.kind == ast::ExprKind::name ? &arg.name : nullptr;
            if (arg.kind == ast::ExprKind::field && arg.operands[0]->kind == ast::ExprKind::name)
                for (std::uint32_t i : c_.lookup_all(cx_.module, arg.operands[0]->name.text))
                    if (c_.sym(i).kind == SymbolKind::alias) {
                        ++c_.sym(i).uses;
                        module = alias_module(c_.sym(i));
                        n = &arg.name;
                    }
            if (!n) {
                error("E0458", arg.range, "`behaviour_id` takes the name of a catalogue");
                return result;
            }
            const auto found = c_.lookup_all(module, n->text);
            for (std::uint32_t i : found)
                if (c_.sym(i).kind == SymbolKind::catalogue) {
                    ++c_.sym(i).uses;
                    bind(e, Binding::Kind::symbol, i);
                    bind(arg, Binding::Kind::symbol, i);
                    return result;
                }
            std::vector<std::string> names;
            for (std::uint32_t i : catalogues_in(module)) names.push_back(c_.sym(i).name);
            error("E0458", arg.range,
                  found.empty() ? fmt::format("unknown catalogue `{}`", n->text)
                                : fmt::format("`{}` is {}, not a catalogue", n->text, with_article(c_.sym(found[0]).kind)),
                  did_you_mean(n->text, names));
            return result;
        }
        const std::vector<std::uint32_t> visible = catalogues_in(cx_.module);
        if (visible.empty()) {
            error("E0457", e.range, "no catalogue is visible here, so `behaviour_id()` has nothing to match the run against",
                  "import the file that declares the catalogue of behaviours");
            return result;
        }
        if (visible.size() > 1) {
            std::vector<std::string> names;
            for (std::uint32_t i : visible) names.push_back("`" + c_.sym(i).name + "`");
            auto& d = error("E0457", e.range,
                            fmt::format("`behaviour_id()` cannot tell which catalogue to use: {} are visible", fmt::join(names, ", ")),
                            fmt::format("name one, e.g. `behaviour_id({})`", c_.sym(visible[0]).name));
            for (std::uint32_t i : visible) d.notes.push_back({c_.sym(i).range, "a catalogue declared here"});
            return result;
        }
        ++c_.sym(visible[0]).uses;
        bind(e, Binding::Kind::symbol, visible[0]);
        return result;
    }

    // `decide(input: value, …)` supplies every blackboard input of the program.
    TypeId decide(const ast::Expr& e) {
        std::vector<std::string> inputs;
        std::vector<TypeId> input_types;
        for (std::uint32_t i = 0; i < c_.out().symbols.size(); ++i) {
            const Symbol& s = c_.sym(i);
            if (s.kind == SymbolKind::input && !c_.lookup_all(cx_.module, s.name).empty()) {
                inputs.push_back(s.name);
                input_types.push_back(s.type);
                ++c_.sym(i).uses;
            }
        }
        for (const ast::Arg& a : e.args)
            if (!a.label) {
                error("E0412", a.value->range, "`decide` takes the blackboard by name, e.g. `decide(level: x)`");
                return t_.behaviour();
            }
        auto got = named(e, "decide", inputs, 0, "input");
        std::vector<std::string> missing;
        for (std::size_t i = 0; i < got.size(); ++i) {
            if (got[i]) want(*got[i], input_types[i], fmt::format("input `{}`", inputs[i]).c_str());
            else missing.push_back(inputs[i]);
        }
        if (!missing.empty())
            error("E0413", e.range, fmt::format("`decide` must supply every input; missing: {}", fmt::join(missing, ", ")));
        return t_.behaviour();
    }

    // ------------------------------------------------ reductions

    TypeId reduce(const ast::Expr& e) {
        const ast::Expr& callee = *e.operands[0];
        const std::string f = callee.kind == ast::ExprKind::name ? callee.name.text : std::string();
        if (std::find(reducers().begin(), reducers().end(), f) == reducers().end()) {
            error("E0414", callee.range, fmt::format("`{}` is not a reduction", f.empty() ? format_expr(callee) : f),
                  fmt::format("the reductions are {}", fmt::join(reducers(), ", ")));
            return t_.error();
        }
        const TypeId source = sub(*e.operands[1]);
        TypeId element = t_.error();
        bool over_list = false;
        if (t_.kind(source) == TypeKind::dist) {
            element = t_.bin();
        } else if (t_.kind(source) == TypeKind::list) {
            element = t_.info(source).element;
            over_list = true;
        } else if (!bad(source)) {
            error("E0415", e.operands[1]->range, fmt::format("a reduction runs over a distribution or a list, not {}", name_of(source)));
        }
        c_.locals().push_back({e.name.text, element, e.name.range, false, false});
        if (e.where) want(*e.where, t_.boolean(), "a reduction's `where`");
        TypeId body = t_.error();
        TypeId result = t_.error();
        if (one_of(f, {"count", "any", "all"})) {
            want(*e.operands[2], t_.boolean(), fmt::format("the body of `{}`", f).c_str());
            result = f == "count" ? t_.integer() : t_.boolean();
        } else if (f == "map") {
            body = sub(*e.operands[2]);
            result = t_.list(body);
        } else {
            body = numeric(*e.operands[2], fmt::format("the body of `{}`", f).c_str());
            if (f == "sum") result = body;
            else if (f == "max" || f == "min") result = over_list ? t_.optional(body) : body;
            else result = over_list ? t_.optional(element) : element;  // argmax / argmin
        }
        if (!c_.locals().back().used && !e.name.text.starts_with("_"))
            c_.diags().warning("W0002", e.name.range, fmt::format("`{}` is never used", e.name.text));
        c_.locals().pop_back();
        return bad(source) ? t_.error() : result;
    }

    TypeId string(const ast::Expr& e) {
        for (const ast::StringPart& p : e.parts) {
            if (!p.expr) continue;
            const TypeId t = sub(*p.expr);
            // A threshold shows nothing a reader could use: its value is what its tests report.
            if (t == t_.unit() || t_.kind(t) == TypeKind::dist || t_.kind(t) == TypeKind::continuous || t_.kind(t) == TypeKind::agent ||
                t_.kind(t) == TypeKind::threshold)
                error("E0416", p.expr->range, fmt::format("{} cannot be shown in a string", with_article(name_of(t))));
        }
        return t_.string();
    }

    TypeId check(const ast::Expr& e) {
        switch (e.kind) {
            case ast::ExprKind::integer: return t_.integer();
            case ast::ExprKind::number: return t_.number();
            case ast::ExprKind::boolean: return t_.boolean();
            case ast::ExprKind::none: return t_.none();
            case ast::ExprKind::string: return string(e);
            case ast::ExprKind::name: return name(e);
            case ast::ExprKind::unary: return unary(e);
            case ast::ExprKind::binary: return binary(e);
            case ast::ExprKind::conditional: return conditional(e);
            case ast::ExprKind::let: return let(e);
            case ast::ExprKind::match: return match(e);
            case ast::ExprKind::call: return call(e);
            case ast::ExprKind::reduce: return reduce(e);
            case ast::ExprKind::field: return field(e);
            case ast::ExprKind::index: return index(e);
            case ast::ExprKind::list: return list(e);
        }
        return t_.error();
    }
};

TypeId Checker::expr(const ast::Expr& e, Context& cx) {
    if (expression_depth_ >= max_expression_depth) {
        too_deep(e.range);
        return types_.error();
    }
    ++expression_depth_;
    reached_ = std::max(reached_, expression_depth_);
    const TypeId t = ExprChecker(*this, cx).run(e);
    --expression_depth_;
    return t;
}

void Checker::too_deep(Range where) {
    if (!too_deep_reported_) {
        const std::string chain =
            checking_.size() >= 2 ? fmt::format(" (`{}` → `{}` → …)", sym(checking_.front()).name, sym(checking_[1]).name) : "";
        diags_.error("E0333", where,
                     fmt::format("expressions and the definitions they use nest more than {} deep here{}", max_expression_depth, chain),
                     "compute intermediate results in fewer, shallower steps");
    }
    too_deep_reported_ = true;
}

TypeId Checker::expect_type(const ast::Expr& e, Context& cx, TypeId want, const char* what) {
    const TypeId got = expr(e, cx);
    if (types_.kind(got) == TypeKind::error) return got;
    if (!types_.assignable(got, want)) {
        std::string help;
        if (types_.is_optional(got) && types_.assignable(types_.strip_optional(got), want))
            help = "the value may be `none`: supply a default with `??`";
        else if (types_.kind(got) == TypeKind::number && types_.kind(want) == TypeKind::integer)
            help = "convert with `round(x, 0, half_even)`, `floor(x)` or `ceil(x)`";
        diags_.error("E0379", e.range, fmt::format("{} must be {}, but this is {}", what, type_name(want), type_name(got)), help);
        return types_.error();
    }
    return want;
}

const Symbol* Checker::constant_named(const ast::Expr& name, std::uint32_t module) {
    for (std::uint32_t i : lookup_all(module, name.name.text)) {
        const Symbol& s = sym(i);
        if (s.kind == SymbolKind::constant && s.decl->value && s.decl->value.get() != &name) return &s;
    }
    return nullptr;
}

std::optional<std::int64_t> Checker::constant_integer(const ast::Expr& e, std::uint32_t module, int depth) {
    if (depth > 64) return std::nullopt;   // as constant_number
    switch (e.kind) {
        case ast::ExprKind::integer: return e.int_value;
        case ast::ExprKind::unary: {
            auto a = e.op == "-" ? constant_integer(*e.operands[0], module, depth + 1) : std::nullopt;
            std::int64_t r = 0;
            if (!a || __builtin_sub_overflow(std::int64_t{0}, *a, &r)) return std::nullopt;
            return r;
        }
        case ast::ExprKind::binary: {
            auto a = constant_integer(*e.operands[0], module, depth + 1), b = constant_integer(*e.operands[1], module, depth + 1);
            if (!a || !b) return std::nullopt;
            std::int64_t r = 0;
            if (e.op == "+") return __builtin_add_overflow(*a, *b, &r) ? std::nullopt : std::optional(r);
            if (e.op == "-") return __builtin_sub_overflow(*a, *b, &r) ? std::nullopt : std::optional(r);
            if (e.op == "*") return __builtin_mul_overflow(*a, *b, &r) ? std::nullopt : std::optional(r);
            if (e.op == "%" && *b != 0) {   // Python's %, as the evaluator computes it; x % -1 is 0
                if (*b == -1) return std::int64_t{0};
                r = *a % *b;
                if (r != 0 && ((r < 0) != (*b < 0))) r += *b;
                return r;
            }
            return std::nullopt;
        }
        case ast::ExprKind::name: {
            const Symbol* s = constant_named(e, module);
            return s ? constant_integer(*s->decl->value, s->module, depth + 1) : std::nullopt;
        }
        default: return std::nullopt;
    }
}

std::int64_t Checker::int_bound(const ast::Expr& e, double folded, std::uint32_t module, bool upper) {
    if (auto exact = constant_integer(e, module)) return *exact;
    // A bound that is a number: the ints inside it, within the ints there are (2^63 is not one).
    const double d = upper ? std::floor(folded) : std::ceil(folded);
    if (d >= 9223372036854775808.0) return std::numeric_limits<std::int64_t>::max();
    if (d < -9223372036854775808.0) return std::numeric_limits<std::int64_t>::min();
    return static_cast<std::int64_t>(d);
}

std::optional<double> Checker::constant_number(const ast::Expr& e, std::uint32_t module) {
    return constant_number(e, module, 0);
}

std::optional<double> Checker::constant_number(const ast::Expr& e, std::uint32_t module, int depth) {
    if (depth > 64) return std::nullopt;  // a constant defined through itself; the cycle is reported elsewhere
    switch (e.kind) {
        case ast::ExprKind::integer: return static_cast<double>(e.int_value);
        case ast::ExprKind::number: return e.number_value;
        case ast::ExprKind::unary:
            if (e.op == "-")
                if (auto v = constant_number(*e.operands[0], module, depth + 1)) return -*v;
            return std::nullopt;
        case ast::ExprKind::binary: {
            auto a = constant_number(*e.operands[0], module, depth + 1), b = constant_number(*e.operands[1], module, depth + 1);
            if (!a || !b) return std::nullopt;
            double r = 0;
            if (e.op == "+") {
                r = *a + *b;
            } else if (e.op == "-") {
                r = *a - *b;
            } else if (e.op == "*") {
                r = *a * *b;
            } else if (e.op == "/" && *b != 0) {
                r = *a / *b;
            } else if (e.op == "%" && *b != 0) {  // Python's %, as the evaluator computes it
                r = std::fmod(*a, *b);
                if (r != 0 && ((r < 0) != (*b < 0))) r += *b;
            } else {
                return std::nullopt;
            }
            if (!std::isfinite(r)) return std::nullopt;
            return r;
        }
        case ast::ExprKind::name: {
            const Symbol* s = constant_named(e, module);
            return s ? constant_number(*s->decl->value, s->module, depth + 1) : std::nullopt;
        }
        default: return std::nullopt;
    }
}

}  // namespace ethos::check
