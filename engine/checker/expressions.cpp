// Typing expressions: the entry (`Checker::expr`, its depth guard, `expect_type`), operators, if/let/match, reductions.
#include <algorithm>
#include <fmt/format.h>

#include "engine/checker/expressions_impl.hpp"
#include "grammar/formatter.hpp"

namespace ethos::check {

// The help for an optional number used as a number: a default, or a test that narrows it. Only a
// path narrows (narrowing.cpp): anything else, a call's result say, is named first.
std::string ExprChecker::optional_help(const ast::Expr& e) {
    const std::string text = format_expr(e);
    if (!stable_path(e))
        return fmt::format("it may be `none`: supply a default with `?? 0`, or name it and test the name, "
                           "`let v = {} in if v != none then … else …`",
                           text);
    return fmt::format("it may be `none`: supply a default with `?? 0`, or test it first, `if {} != none then … else …`", text);
}

// `t` is the type of `e`, already checked; a threshold is let through when `threshold_ok`.
TypeId ExprChecker::operand_numeric(const ast::Expr& e, TypeId t, const char* what, bool threshold_ok) {
    if (bad(t) || threshold_ok) return t;
    if (!t_.is_numeric(t)) {
        error("E0371", e.range, fmt::format("{} must be a number, but this is {}", what, name_of(t)),
              t_.kind(t) == TypeKind::threshold ? "a threshold can only be compared with a number, e.g. `v.utility >= v.positive`"
              : t_.is_optional(t) && t_.is_numeric(t_.strip_optional(t)) ? optional_help(e)
                                                                         : std::string());
        return t_.error();
    }
    return t;
}

// ---------------------------------------------------------------- operators

TypeId ExprChecker::unary(const ast::Expr& e) {
    if (e.op == "not") return want(*e.operands[0], t_.boolean(), "the operand of `not`");
    return numeric(*e.operands[0], "the operand of `-`");
}

bool ExprChecker::comparable(TypeId a, TypeId b) const {
    if (bad(a) || bad(b) || a == b) return true;
    if (t_.is_numeric(t_.strip_optional(a)) && t_.is_numeric(t_.strip_optional(b))) return true;
    if (t_.kind(a) == TypeKind::none) return t_.is_optional(b);
    if (t_.kind(b) == TypeKind::none) return t_.is_optional(a);
    return t_.strip_optional(a) == t_.strip_optional(b);
}

TypeId ExprChecker::binary(const ast::Expr& e) {
    const std::string& op = e.op;
    const ast::Expr& l = *e.operands[0];
    const ast::Expr& r = *e.operands[1];
    if (op == "and" || op == "or") {
        want(l, t_.boolean(), fmt::format("the left operand of `{}`", op).c_str());
        const Narrowing narrowing(*this, narrowed_when(l, op == "and"));   // `r` is evaluated only then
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
        if (!t_.is_optional(a) && narrowing_of(l)) {
            // `x != none and (x ?? 0.0) >= t`, as written before narrowing: the fallback is never
            // taken, which changes nothing, so the policy stays valid.
            if (!t_.assignable(b, a)) {
                error("E0373", r.range, fmt::format("the fallback is {}, but the value is {}", name_of(b), name_of(a)));
                return t_.error();
            }
            return a;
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
        // A threshold is compared with a number, or with another threshold (trait against trait),
        // and with nothing else: the comparisons an evaluator makes are then all the character can
        // change, which the analysis relies on (it refuses the second kind: not axis-aligned).
        // An optional number (an absent value's utility, say) is unwrapped first: the hint shows how.
        auto optional_operand = [&](const ast::Expr& x, TypeId t, bool left) {
            if (!t_.is_optional(t) || !t_.is_numeric(t_.strip_optional(t))) return false;
            const std::string text = format_expr(x);
            const std::string fallback = fmt::format("({} ?? {})", text, t_.strip_optional(t) == t_.integer() ? "0" : "0.0");
            const std::string compared = left ? fmt::format("{} {} {}", fallback, op, format_expr(r)) : fmt::format("{} {} {}", format_expr(l), op, fallback);
            error("E0371", x.range, fmt::format("the {} operand of `{}` must be a number, but this is {}", left ? "left" : "right", op, name_of(t)),
                  fmt::format("`{}` may be `none`: {}", text, unwrap_help(text, compared, fmt::format("{} {} {}", format_expr(l), op, format_expr(r)))));
            return true;
        };
        const TypeId a = sub(l);
        const bool ta = t_.kind(a) == TypeKind::threshold;
        if (!optional_operand(l, a, true)) operand_numeric(l, a, fmt::format("the left operand of `{}`", op).c_str(), ta);
        const TypeId b = sub(r);
        const bool tb = t_.kind(b) == TypeKind::threshold;
        if (!optional_operand(r, b, false)) operand_numeric(r, b, fmt::format("the right operand of `{}`", op).c_str(), tb);
        return t_.boolean();
    }
    // + - * / %
    if (op == "+") {
        const TypeId a = sub(l);
        if (t_.kind(a) == TypeKind::string) {
            want(r, t_.string(), "the right operand of `+` on strings");
            return t_.string();
        }
        if (t_.kind(a) == TypeKind::list) {
            const TypeId b = sub(r);
            if (bad(b)) return b;
            if (t_.kind(b) != TypeKind::list) {
                error("E0371", r.range, fmt::format("the right operand of `+` on lists must be a list, but this is {}", name_of(b)),
                      "to add one element, write `append(list, x)`");
                return t_.error();
            }
            return t_.kind(t_.info(b).element) == TypeKind::none ? a
                                                                 : list_with(a, t_.info(b).element, e.range, "elements of the two lists");
        }
        if (bad(a)) {
            sub(r);
            return a;
        }
        if (!t_.is_numeric(a)) {
            error("E0371", l.range, fmt::format("the left operand of `+` must be a number, but this is {}", name_of(a)),
                  t_.is_optional(a) && t_.is_numeric(t_.strip_optional(a)) ? optional_help(l) : std::string());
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

// ---------------------------------------------------------------- if, let, match

TypeId ExprChecker::join_or_report(TypeId a, TypeId b, Range r, const char* what) {
    const TypeId j = t_.join(a, b);
    if (bad(j) && !bad(a) && !bad(b))
        error("E0370", r, fmt::format("the {} have different types: {} and {}", what, name_of(a), name_of(b)));
    return j;
}

TypeId ExprChecker::conditional(const ast::Expr& e) {
    want(*e.operands[0], t_.boolean(), "the condition of `if`");
    TypeId a = t_.error(), b = t_.error();
    {
        const Narrowing narrowing(*this, narrowed_when(*e.operands[0], true));
        a = sub(*e.operands[1]);
    }
    {
        const Narrowing narrowing(*this, narrowed_when(*e.operands[0], false));
        b = sub(*e.operands[2]);
    }
    return join_or_report(a, b, e.range, "branches of `if`");
}

TypeId ExprChecker::let(const ast::Expr& e) {
    const TypeId v = sub(*e.operands[0]);
    c_.locals().push_back({e.name.text, v, e.name.range, false, false});
    const TypeId body = sub(*e.operands[1]);
    if (!c_.locals().back().used && !e.name.text.starts_with("_"))
        c_.diags().warning("W0002", e.name.range, fmt::format("`{}` is never used", e.name.text));
    c_.locals().pop_back();
    return body;
}

// `iterate x = init up to n { body }`; n at most 10^6 (an evaluation's budget is 10^7 operations).
static constexpr std::int64_t max_iterate_rounds = 1'000'000;

// x is init, then body's value, until body gives x again or n rounds have run; n is a positive int
// constant (so every evaluation stays bounded), and the body gives x's type.
TypeId ExprChecker::iterate(const ast::Expr& e) {
    const TypeId v = sub(*e.operands[0]);
    const ast::Expr& bound = *e.operands[1];
    const TypeId bt = sub(bound);
    const auto rounds = bad(bt) ? std::optional<std::int64_t>(1) : c_.constant_integer(bound, cx_.module);
    if (!rounds || *rounds < 1 || *rounds > max_iterate_rounds)
        error("E0690", bound.range,
              fmt::format("the most rounds of an `iterate` must be an int constant from 1 to {}", max_iterate_rounds),
              "write the bound as a number or a `const`, e.g. `up to 100`; the operation budget still bounds the rounds' work");
    c_.locals().push_back({e.name.text, v, e.name.range, false, false});
    const TypeId body = sub(*e.operands[2]);
    if (!bad(v) && !bad(body) && !t_.assignable(body, v))
        error("E0691", e.operands[2]->range,
              fmt::format("the body of an `iterate` must give {}, the type of `{}`, but this is {}", name_of(v), e.name.text, name_of(body)),
              "each round's value becomes the variable's next value; give the initial value the type of the rounds");
    if (!c_.locals().back().used && !e.name.text.starts_with("_"))
        c_.diags().warning("W0002", e.name.range, fmt::format("`{}` is never used", e.name.text));
    c_.locals().pop_back();
    return bad(v) ? body : v;
}

TypeId ExprChecker::match(const ast::Expr& e) {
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

void ExprChecker::pattern_path(const ast::Pattern& p, TypeId base, std::set<std::string>& covered) {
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
        c_.out().bind(p, Binding{Binding::Kind::enum_member, t_.info(base).ref, member});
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
            error("E0345", p.range, fmt::format("`{}` is not a behaviour", p.path[0].text), not_a_behaviour_help(p.path[0].text, names));
            return;
        }
        ++c_.sym(*it).uses;
        c_.out().bind(p, Binding{Binding::Kind::symbol, *it, 0});
        if (!covered.insert(p.path[0].text).second)
            c_.diags().warning("W0003", p.range, fmt::format("`{}` is matched twice; this arm is never used", p.path[0].text));
        return;
    }
    std::string shown;
    for (const auto& n : p.path) shown += (shown.empty() ? "" : ".") + n.text;
    error("E0391", p.range, fmt::format("the pattern `{}` cannot match {}", shown, with_article(name_of(base))));
}

// ---------------------------------------------------------------- reductions

TypeId ExprChecker::reduce(const ast::Expr& e) {
    const ast::Expr& callee = *e.operands[0];
    const std::string f = callee.kind == ast::ExprKind::name ? callee.name.text : std::string();
    const std::optional<std::uint32_t> index = f.empty() ? std::nullopt : reductions::find(f);
    if (!index) {
        error("E0414", callee.range, fmt::format("`{}` is not a reduction", f.empty() ? format_expr(callee) : f),
              fmt::format("the reductions are {}", reductions::names()));
        return t_.error();
    }
    const reductions::Reduction& reduction = reductions::at(*index);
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
    const Narrowing narrowing(*this, e.where ? narrowed_when(*e.where, true) : std::vector<Narrowed>{});   // the body sees only those elements
    const std::string what = fmt::format("the body of `{}`", f);
    TypeId body = t_.error();
    switch (reduction.body) {
        case reductions::Body::boolean: body = want(*e.operands[2], t_.boolean(), what.c_str()); break;
        case reductions::Body::numeric: body = numeric(*e.operands[2], what.c_str()); break;
        case reductions::Body::any: body = sub(*e.operands[2]); break;
    }
    TypeId result = t_.error();
    switch (reduction.result) {
        case reductions::Result::integer: result = t_.integer(); break;
        case reductions::Result::boolean: result = t_.boolean(); break;
        case reductions::Result::body: result = body; break;
        case reductions::Result::body_or_none: result = over_list ? t_.optional(body) : body; break;
        case reductions::Result::element_or_none: result = over_list ? t_.optional(element) : element; break;
        case reductions::Result::list_of_body: result = t_.list(body); break;
    }
    if (!c_.locals().back().used && !e.name.text.starts_with("_"))
        c_.diags().warning("W0002", e.name.range, fmt::format("`{}` is never used", e.name.text));
    c_.locals().pop_back();
    return bad(source) ? t_.error() : result;
}

// ---------------------------------------------------------------- strings, and the dispatch by kind

TypeId ExprChecker::string(const ast::Expr& e) {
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

TypeId ExprChecker::check(const ast::Expr& e) {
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
        case ast::ExprKind::iterate: return iterate(e);
        case ast::ExprKind::match: return match(e);
        case ast::ExprKind::call: return call(e);
        case ast::ExprKind::reduce: return reduce(e);
        case ast::ExprKind::field: return field(e);
        case ast::ExprKind::index: return index(e);
        case ast::ExprKind::list: return list(e);
    }
    return t_.error();
}

// ---------------------------------------------------------------- the entry: depth guard and expected types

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

}  // namespace ethos::check
