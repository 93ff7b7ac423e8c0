// Typing calls: of functions, record constructors, the built-ins and the scenario interpreter's host functions.
#include <algorithm>
#include <fmt/format.h>

#include "engine/checker/expressions_impl.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::check {
namespace {

// The rounding modes' names, from numerics' one table of them.
const std::vector<std::string>& rounding_modes() {
    static const std::vector<std::string> modes = [] {
        std::vector<std::string> out;
        for (const num::RoundingName& r : num::rounding_names()) out.emplace_back(r.name);
        return out;
    }();
    return modes;
}

// The names a call may use without declaring them: the built-ins (engine/builtins) and the
// scenario interpreter's host functions.
const std::vector<std::string>& builtin_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const builtins::Builtin& b : builtins::all())
            if (b.callable) out.emplace_back(b.name);
        for (const char* host : {"receive", "send", "note", "decide", "last_recommended", "last_desirability", "last_acceptable",
                                 "last_verdict", "executed", "recommended", "timeline", "behaviour_id"})
            out.emplace_back(host);
        return out;
    }();
    return names;
}

}  // namespace

// ---------------------------------------------------------------- calls

bool ExprChecker::positional(const ast::Expr& e, std::size_t n, const std::string& fname) {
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
std::vector<const ast::Expr*> ExprChecker::named(const ast::Expr& e, const std::string& fname,
                                                 const std::vector<std::string>& params, std::size_t required,
                                                 const char* noun) {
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

TypeId ExprChecker::call(const ast::Expr& e) {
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
    if (reductions::find(f)) {
        error("E0401", e.range, fmt::format("`{}` is a reduction: write `{}(x in list: expression)`", f, f));
        return t_.error();
    }
    error("E0402", callee.range,
          found.empty() ? fmt::format("unknown function `{}`", f) : fmt::format("`{}` is {}, not a function", f, with_article(c_.sym(found.front()).kind)),
          found.empty() ? check::unknown_name_help(f, names) : did_you_mean(f, names));
    for (const ast::Arg& a : e.args) sub(*a.value);
    return t_.error();
}

TypeId ExprChecker::user_call(std::uint32_t index, const ast::Expr& e) {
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

TypeId ExprChecker::construct(Symbol& s, const ast::Expr& e) {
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
TypeId ExprChecker::builtin(const std::string& f, const ast::Expr& e) {
    const auto index = builtins::find(f);
    if (!index) return scenario_builtin(f, e);
    const builtins::Builtin& b = builtins::at(*index);
    if (!b.module.empty())
        c_.require_import(cx_.module, b.module, "E0470", e.operands[0]->range,
                          fmt::format("`{}` belongs to the standard module `{}`, which this file does not import", f, b.module));
    if (b.draws) where_drawn(b, e);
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
TypeId ExprChecker::numbers(const builtins::Builtin& b, const ast::Expr& e) {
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
TypeId ExprChecker::own_rule(const builtins::Builtin& b, const ast::Expr& e) {
    using builtins::Typing;
    switch (b.typing) {
        case Typing::rounding: return rounding_call(b, e);
        case Typing::enum_code:
        case Typing::enum_text: return enum_call(b, e);
        case Typing::enum_parse: return parse_call(b, e);
        case Typing::length:
        case Typing::membership:
        case Typing::first_element:
        case Typing::list_text:
        case Typing::joined: return list_call(b, e);
        case Typing::appended:
        case Typing::int_range:
        case Typing::string_test:
        case Typing::string_split: return sequence_call(b, e);
        case Typing::failure:
            if (positional(e, 1, std::string(b.name))) want(*e.args[0].value, t_.string(), "the message of `fail`");
            return t_.never();
        case Typing::distribution: return distribution_call(b, e);
        case Typing::discretise: return discretise_call(b, e);
        case Typing::random_range:
        case Typing::list_choice:
        case Typing::list_shuffle: return random_call(b, e);
        default: return t_.error();   // Typing::interpolation: no call names it
    }
}

// round(x, digits, mode): the mode is one of rounding_modes(), by name.
TypeId ExprChecker::rounding_call(const builtins::Builtin& b, const ast::Expr& e) {
    const auto& args = e.args;
    if (!positional(e, 3, std::string(b.name))) return t_.number();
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

// code(e), label(e), name(b): an enum value (or, but for `code`, a behaviour).
TypeId ExprChecker::enum_call(const builtins::Builtin& b, const ast::Expr& e) {
    const std::string f(b.name);
    const auto& args = e.args;
    if (!positional(e, 1, f)) return t_.error();
    const TypeId t = t_.strip_optional(sub(*args[0].value));
    const bool ok = t_.kind(t) == TypeKind::enumeration || (f != "code" && t_.kind(t) == TypeKind::behaviour);
    if (!bad(t) && !ok)
        error("E0405", args[0].value->range, fmt::format("`{}` takes an enum value{}, not {}", f, f == "code" ? "" : " or a behaviour", name_of(t)));
    return f == "code" ? t_.integer() : t_.string();
}

// parse(E, s): E names an enum visible here (the argument is a name, not a value), s a string.
TypeId ExprChecker::parse_call(const builtins::Builtin& b, const ast::Expr& e) {
    if (!positional(e, 2, std::string(b.name))) return t_.error();
    want(*e.args[1].value, t_.string(), "the label to parse");
    const ast::Expr& named = *e.args[0].value;
    std::optional<std::uint32_t> pick;
    if (named.kind == ast::ExprKind::name)
        for (std::uint32_t i : c_.lookup_all(cx_.module, named.name.text))
            if (c_.sym(i).kind == SymbolKind::enumeration) pick = i;
    if (!pick) {
        std::vector<std::string> names;
        for (const Symbol& s : c_.out().symbols)
            if (s.kind == SymbolKind::enumeration && !c_.lookup_all(cx_.module, s.name).empty()) names.push_back(s.name);
        const std::string help = named.kind == ast::ExprKind::name ? did_you_mean(named.name.text, names) : std::string();
        error("E0650", named.range, "`parse` takes the name of an enum first, e.g. `parse(Room, text)`",
              !help.empty()       ? help
              : names.empty()     ? std::string("no enum is visible here")
                                  : fmt::format("the enums visible here are {}", fmt::join(names, ", ")));
        return t_.error();
    }
    ++c_.sym(*pick).uses;
    const TypeId t = c_.sym(*pick).type;
    c_.out().set_type(named, t);   // the compiler reads the enum from it
    return t_.optional(t);
}

// len, contains, first, pylist and join: a list first (len: or a string).
TypeId ExprChecker::list_call(const builtins::Builtin& b, const ast::Expr& e) {
    using builtins::Typing;
    const std::string f(b.name);
    const auto& args = e.args;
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
    if (!positional(e, b.typing == Typing::joined ? 2 : 1, f)) return t_.string();
    const TypeId l = sub(*args[0].value);
    if (!bad(l) && t_.kind(l) != TypeKind::list)
        error("E0405", args[0].value->range, fmt::format("`{}` takes a list, not {}", b.typing == Typing::joined ? "join" : "pylist", name_of(l)));
    if (b.typing == Typing::joined) want(*args[1].value, t_.string(), "the separator");
    return t_.string();
}

// The list type that holds the elements of `list` and `element` too: `[]` takes the element's
// type, an int joins a list of numbers, `none` makes the elements optional.
TypeId ExprChecker::list_with(TypeId list, TypeId element, Range r, const char* what) {
    const TypeId held = t_.info(list).element;
    if (t_.kind(held) == TypeKind::none) return t_.list(element);
    if (t_.kind(element) == TypeKind::none && t_.is_optional(held)) return list;
    return t_.list(join_or_report(held, element, r, what));
}

// append, range, starts_with, ends_with, split: what a world builds its lists and reads its strings with.
TypeId ExprChecker::sequence_call(const builtins::Builtin& b, const ast::Expr& e) {
    using builtins::Typing;
    const std::string f(b.name);
    const auto& args = e.args;
    switch (b.typing) {
        case Typing::appended: {
            if (!positional(e, 2, f)) return t_.error();
            const TypeId l = sub(*args[0].value);
            const TypeId x = sub(*args[1].value);
            if (bad(l)) return l;
            if (t_.kind(l) != TypeKind::list) {
                error("E0405", args[0].value->range, fmt::format("`append` takes a list, not {}", name_of(l)));
                return t_.error();
            }
            return bad(x) ? l : list_with(l, x, args[1].value->range, "list's elements and the appended value");
        }
        case Typing::int_range:
            if (positional(e, 1, f)) want(*args[0].value, t_.integer(), "the count of `range`");
            return t_.list(t_.integer());
        case Typing::string_test:
        case Typing::string_split:
            if (positional(e, 2, f)) {
                want(*args[0].value, t_.string(), fmt::format("the first argument of `{}`", f).c_str());
                want(*args[1].value, t_.string(), fmt::format("the {} of `{}`", b.params[1].name, f).c_str());
            }
            return b.typing == Typing::string_test ? t_.boolean() : t_.list(t_.string());
        default: return t_.error();
    }
}

// A draw from the run's generator is made by the world as it runs: in a handler or an agent's
// initial value. The governor half may draw only in its `tie_break:`, from a generator seeded per
// decision (the decision's seed), so that every other part of a decision stays a function of its
// inputs; nor may a `fn`, which the governor could call.
void ExprChecker::where_drawn(const builtins::Builtin& b, const ast::Expr& e) {
    if (cx_.where == Where::statement || cx_.where == Where::world) return;
    if (cx_.draws) return;
    const std::string f(b.name);
    switch (cx_.where) {
        case Where::governor:
        case Where::weight:
        case Where::explanation:
            error("E0510", e.range, fmt::format("`{}` draws from the run's random generator, which the governor half may not use", f),
                  "a decision is a function of its inputs: draw in the world and give the result to `decide` on the blackboard");
            break;
        case Where::function:
            error("E0510", e.range, fmt::format("`{}` draws from the run's random generator, which a `fn` may not use", f),
                  "a `fn` can be called by the governor, whose decisions are functions of their inputs: draw in the world's handler and pass the value to the `fn`");
            break;
        default:
            error("E0510", e.range, fmt::format("`{}` draws from the run's random generator, which exists only while a world runs", f),
                  "draw in an agent's handler (`on step`, `on <behaviour>`) or an agent's initial value");
            break;
    }
}

// randrange(stop) or randrange(start, stop[, step]): ints; choice(list<T>) -> T; shuffle(list<T>) -> list<T>.
TypeId ExprChecker::random_call(const builtins::Builtin& b, const ast::Expr& e) {
    using builtins::Typing;
    const std::string f(b.name);
    const auto& args = e.args;
    if (b.typing == Typing::random_range) {
        for (const ast::Arg& a : args)
            if (a.label) {
                error("E0395", a.label->range, "`randrange` takes no named arguments", "write randrange(stop) or randrange(start, stop, step)");
                return t_.integer();
            }
        if (args.empty() || args.size() > 3) {
            error("E0396", e.range, fmt::format("`randrange` takes 1 to 3 arguments, but {} {} given", args.size(), args.size() == 1 ? "was" : "were"),
                  "write randrange(stop) or randrange(start, stop, step)");
            for (const ast::Arg& a : args) sub(*a.value);
            return t_.integer();
        }
        static constexpr const char* what[3][3] = {{"the stop of `randrange`"},
                                                   {"the start of `randrange`", "the stop of `randrange`"},
                                                   {"the start of `randrange`", "the stop of `randrange`", "the step of `randrange`"}};
        for (std::size_t i = 0; i < args.size(); ++i) want(*args[i].value, t_.integer(), what[args.size() - 1][i]);
        return t_.integer();
    }
    if (!positional(e, 1, f)) return t_.error();
    const TypeId l = sub(*args[0].value);
    if (bad(l)) return l;
    if (t_.kind(l) != TypeKind::list) {
        error("E0405", args[0].value->range, fmt::format("`{}` takes a list, not {}", f, name_of(l)));
        return t_.error();
    }
    return b.typing == Typing::list_choice ? t_.info(l).element : l;
}

std::vector<std::string> ExprChecker::param_names(const builtins::Builtin& b) {
    std::vector<std::string> params;
    for (std::size_t i = 0; i < b.param_count(); ++i) params.emplace_back(b.params[i].name);
    return params;
}

// A continuous distribution's constructor: every parameter a number.
TypeId ExprChecker::distribution_call(const builtins::Builtin& b, const ast::Expr& e) {
    auto got = named(e, std::string(b.name), param_names(b), b.required);
    for (std::size_t i = 0; i < got.size(); ++i)
        if (got[i]) numeric(*got[i], std::string(b.params[i].what).c_str());
    return t_.continuous();
}

// discretise(d, from, to, width, by): constant bins, of which there are not too many.
TypeId ExprChecker::discretise_call(const builtins::Builtin& b, const ast::Expr& e) {
    auto got = named(e, std::string(b.name), param_names(b), b.required);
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

TypeId ExprChecker::scenario_builtin(const std::string& f, const ast::Expr& e) {
    const bool in_statement = cx_.where == Where::statement;
    const bool in_expect = cx_.where == Where::expectation;
    if (one_of(f, {"receive", "send", "note", "decide", "last_recommended", "last_desirability", "last_acceptable", "last_verdict"}) &&
        !in_statement) {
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
    // The run's last decision, whichever agent made it: its recommended set in proposal order
    // (empty before the first), and a candidate's desirability and acceptability (`none` before the
    // first decision, or for a behaviour that was not proposed to it).
    if (f == "last_recommended") {
        positional(e, 0, f);
        return t_.list(t_.behaviour());
    }
    if (f == "last_desirability" || f == "last_acceptable") {
        if (positional(e, 1, f)) want(*args[0].value, t_.behaviour(), "a candidate's behaviour");
        return t_.optional(f == "last_acceptable" ? t_.boolean() : t_.number());
    }
    if (f == "last_verdict") return last_verdict(e);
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
TypeId ExprChecker::behaviour_id(const ast::Expr& e) {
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
TypeId ExprChecker::decide(const ast::Expr& e) {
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

// `last_verdict(b)`: the verdict the evaluator gave candidate `b` at the run's last decision, of
// type `V?` where `V` is the verdict record of the governor the run decides with. A run decides
// with the program's governor, so the type is known only when the program has one (E0740), or
// several whose evaluators give one verdict record (E0741); never a dynamically typed value.
// A governor not yet checked is checked here, apart from the world (Checker::governor_evaluator).
TypeId ExprChecker::last_verdict(const ast::Expr& e) {
    if (positional(e, 1, "last_verdict")) want(*e.args[0].value, t_.behaviour(), "a candidate's behaviour");
    std::vector<std::uint32_t> governors;
    for (std::uint32_t i = 0; i < c_.out().symbols.size(); ++i)
        if (c_.sym(i).kind == SymbolKind::governor) governors.push_back(i);
    if (governors.empty()) {
        error("E0740", e.range, "`last_verdict` gives the verdict of the governor the world decides with, but this program has no governor",
              "check the world with the policy it runs with: import it (`import \"p.policy\";`) or name it in the scenario "
              "(`policy \"p.policy\";`)");
        return t_.error();
    }
    struct Verdict {
        std::uint32_t governor, function, record;
    };
    std::vector<Verdict> verdicts;   // copied: checking the next governor may move the evaluators
    for (std::uint32_t g : governors) {
        const EvaluatorInfo* found = c_.governor_evaluator(g);
        if (!found) return t_.error();   // its evaluator was refused, and said so
        verdicts.push_back({g, found->function, found->shape.verdict_record});
    }
    const std::uint32_t record = verdicts.front().record;
    const bool one = std::all_of(verdicts.begin(), verdicts.end(), [&](const Verdict& v) { return v.record == record; });
    if (!one) {
        auto& d = error("E0741", e.range, "`last_verdict` cannot be typed: the governors of this program give different verdicts",
                        "a run decides with one governor: check the world with the policy it runs with alone, or give the "
                        "governors evaluators of one verdict record");
        for (const Verdict& v : verdicts)
            d.notes.push_back({c_.sym(v.governor).range,
                               fmt::format("governor `{}` decides with `{}`, whose verdict is `{}`", c_.sym(v.governor).name,
                                           c_.sym(v.function).name, c_.out().records[v.record].name)});
        return t_.error();
    }
    return t_.optional(t_.record(record));
}

}  // namespace ethos::check
