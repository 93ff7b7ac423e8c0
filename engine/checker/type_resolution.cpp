// Types: enum and record declarations, `resolve_type` and range bounds, and the constant folding they need.
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "engine/checker/checker_impl.hpp"
#include "grammar/formatter.hpp"

namespace ethos::check {

// ---------------------------------------------------------------- types

void Checker::declare_types() {
    // Enumerations and records get their table entries first, so that fields may name any of them.
    for (Symbol& s : p_.symbols) {
        if (s.kind == SymbolKind::enumeration) {
            s.index = static_cast<std::uint32_t>(p_.enums.size());
            EnumInfo info{s.name, {}};
            std::map<std::string, Range> seen_names;
            std::map<std::int64_t, Range> seen_codes;
            std::int64_t next = 0;
            for (const ast::EnumMember& m : s.decl->members) {
                if (auto [it, fresh] = seen_names.emplace(m.name.text, m.name.range); !fresh) {
                    auto& d = diags_.error("E0302", m.name.range,
                                           fmt::format("enum `{}` has two members named `{}`", s.name, m.name.text));
                    d.notes.push_back({it->second, "first declared here"});
                }
                const std::int64_t code = m.code.value_or(next);
                if (auto [it, fresh] = seen_codes.emplace(code, m.range); !fresh) {
                    auto& d = diags_.error("E0303", m.range,
                                           fmt::format("enum `{}` gives the code {} to two members", s.name, code));
                    d.notes.push_back({it->second, "first used here"});
                }
                next = code + 1;
                info.members.push_back({m.name.text, code, m.label.value_or(m.name.text)});
            }
            if (s.decl->members.empty())
                diags_.error("E0304", s.range, fmt::format("enum `{}` has no members", s.name));
            p_.enums.push_back(std::move(info));
            s.type = types_.enumeration(s.index);
        } else if (s.kind == SymbolKind::record) {
            s.index = static_cast<std::uint32_t>(p_.records.size());
            p_.records.push_back({s.name, {}});
            s.type = types_.record(s.index);
        }
    }
    for (Symbol& s : p_.symbols) {
        if (s.kind != SymbolKind::record) continue;
        std::map<std::string, Range> seen;
        for (const ast::Field& f : s.decl->fields) {
            if (auto [it, fresh] = seen.emplace(f.name.text, f.name.range); !fresh) {
                auto& d = diags_.error("E0302", f.name.range,
                                       fmt::format("record `{}` has two fields named `{}`", s.name, f.name.text));
                d.notes.push_back({it->second, "first declared here"});
            }
            p_.records[s.index].fields.emplace_back(f.name.text, resolve_type(*f.type, s.module));
        }
    }
    // A record that contains itself through plain fields could never be built.
    for (const Symbol& s : p_.symbols) {
        if (s.kind != SymbolKind::record) continue;
        std::vector<std::uint32_t> todo{s.index};
        std::set<std::uint32_t> seen;
        bool cyclic = false;
        while (!todo.empty() && !cyclic) {
            const std::uint32_t r = todo.back();
            todo.pop_back();
            for (const auto& [fname, ftype] : p_.records[r].fields) {
                if (types_.kind(ftype) != TypeKind::record) continue;
                const std::uint32_t inner = types_.info(ftype).ref;
                if (inner == s.index) cyclic = true;
                else if (seen.insert(inner).second) todo.push_back(inner);
            }
        }
        if (cyclic) unbuildable_.insert(s.index);
        if (cyclic)
            diags_.error("E0314", s.range, fmt::format("record `{}` contains itself, so no value of it could be built", s.name),
                         "make the field optional (`T?`) or a list");
    }
}

// A blackboard lays out the value of an input (or a world's param) as a tree of its type, records
// and lists opened: a record that contains itself (through a list or an optional field, which the
// language allows elsewhere) would be an endless tree, and a chain of records thousands long one
// that every stage after the checker recurses along. Walked without recursing, each record once.
void Checker::check_layout(TypeId t, Range where, const std::string& what) {
    enum : std::uint8_t { unvisited, on_stack, done, endless };
    if (layout_.size() < p_.records.size()) layout_.resize(p_.records.size());
    // Optionals and lists around a record or a scalar; lists count as levels.
    const auto unwrap = [&](TypeId x, std::size_t& lists) {
        for (;;) {
            if (types_.is_optional(x)) x = types_.info(x).element;
            else if (types_.kind(x) == TypeKind::list) x = types_.info(x).element, ++lists;
            else return x;
        }
    };
    struct Frame {
        std::uint32_t record;
        std::size_t field = 0, deepest = 0, lists = 0;
    };
    std::size_t lists = 0;
    const TypeId base = unwrap(t, lists);
    std::size_t total = lists;
    std::vector<Frame> stack;
    std::optional<std::uint32_t> cyclic;   // the record it reaches that contains itself
    const auto enter = [&](std::uint32_t r, std::size_t around) {
        layout_[r].state = on_stack;
        stack.push_back({r, 0, 0, around});
    };
    if (types_.kind(base) == TypeKind::record) enter(types_.info(base).ref, lists);
    while (!stack.empty() && !cyclic) {
        const std::size_t top = stack.size() - 1;
        const RecordInfo& info = p_.records[stack[top].record];
        if (stack[top].field == info.fields.size()) {
            Layout& l = layout_[stack[top].record];
            l.state = done;
            l.depth = 1 + stack[top].deepest;
            const std::size_t reached = stack[top].lists + l.depth;
            stack.pop_back();
            if (stack.empty()) total = reached;
            else stack.back().deepest = std::max(stack.back().deepest, reached), ++stack.back().field;
            continue;
        }
        std::size_t around = 0;
        const TypeId field = unwrap(info.fields[stack[top].field].second, around);
        if (types_.kind(field) != TypeKind::record) {
            stack[top].deepest = std::max(stack[top].deepest, around);
            ++stack[top].field;
            continue;
        }
        const std::uint32_t r = types_.info(field).ref;
        if (layout_[r].state == unvisited) {
            enter(r, around);
        } else if (layout_[r].state == done) {
            stack[top].deepest = std::max(stack[top].deepest, around + layout_[r].depth);
            ++stack[top].field;
        } else if (layout_[r].state == endless) {
            cyclic = layout_[r].cycle;
        } else {   // on the stack: `r` contains itself, through the records on the stack from it up
            std::string path;
            for (std::size_t i = 0; i < stack.size(); ++i) {
                if (path.empty() && stack[i].record != r) continue;
                path += fmt::format("`{}.{}` → ", p_.records[stack[i].record].name, p_.records[stack[i].record].fields[stack[i].field].first);
            }
            layout_[r].path = path + fmt::format("`{}`", p_.records[r].name);
            cyclic = r;
        }
    }
    if (cyclic) {
        for (const Frame& f : stack) {
            layout_[f.record].state = endless;
            layout_[f.record].cycle = *cyclic;
        }
        if (unbuildable_.count(*cyclic)) return;   // E0314 says so where the record is declared
        auto& d = diags_.error("E0315", where,
                               fmt::format("{} cannot be laid out on a blackboard: its type `{}` contains itself ({})", what, type_name(t),
                                           layout_[*cyclic].path),
                               "a blackboard holds values of a fixed shape: give it a type that does not contain itself");
        for (const Symbol& s : p_.symbols)
            if (s.kind == SymbolKind::record && s.index == *cyclic) d.notes.push_back({s.range, fmt::format("`{}` is declared here", s.name)});
        return;
    }
    if (total > max_layout_depth)
        diags_.error("E0316", where,
                     fmt::format("{} cannot be laid out on a blackboard: its type `{}` nests records and lists {} levels deep, more than {}", what,
                                 type_name(t), total, max_layout_depth),
                     "flatten the records it is made of");
}

TypeId Checker::resolve_type(const ast::Type& t, std::uint32_t module) {
    TypeId base = types_.error();
    switch (t.kind) {
        case ast::TypeKind::number: base = types_.number(); break;
        case ast::TypeKind::integer: base = types_.integer(); break;
        case ast::TypeKind::boolean: base = types_.boolean(); break;
        case ast::TypeKind::string: base = types_.string(); break;
        case ast::TypeKind::dist: base = types_.dist(); break;
        case ast::TypeKind::bin: base = types_.bin(); break;
        case ast::TypeKind::behaviour: base = types_.behaviour(); break;
        case ast::TypeKind::list: base = types_.list(resolve_type(*t.element, module)); break;
        case ast::TypeKind::named: {
            auto found = lookup_all(module, t.name.text);
            std::optional<std::uint32_t> pick;
            for (std::uint32_t i : found)
                if (sym(i).kind == SymbolKind::enumeration || sym(i).kind == SymbolKind::record) pick = i;
            // Not a keyword: a name only in type position, so `risk_threshold` and a field called
            // `threshold` stay ordinary names.
            if (!pick && found.empty() && t.name.text == "threshold") {
                base = types_.threshold();
                break;
            }
            if (!pick) {
                std::vector<std::string> names{"number", "int", "bool", "string", "dist", "bin", "behaviour", "list", "threshold"};
                for (const Symbol& s : p_.symbols)
                    if ((s.kind == SymbolKind::enumeration || s.kind == SymbolKind::record) && !lookup_all(module, s.name).empty())
                        names.push_back(s.name);
                diags_.error("E0310", t.name.range,
                             found.empty() ? fmt::format("unknown type `{}`", t.name.text)
                                           : fmt::format("`{}` is {}, not a type", t.name.text, with_article(sym(found[0]).kind)),
                             did_you_mean(t.name.text, names));
                return types_.error();
            }
            ++sym(*pick).uses;
            base = sym(*pick).type;
            break;
        }
    }
    if (t.lo) {
        // The constants a bound names are checked first, through the cycle guard: a range naming
        // the constant it types, directly or through others, is E0330, not a range folded from
        // the value it is meant to bound.
        check_constants_named(*t.lo, module);
        check_constants_named(*t.hi, module);
        auto lo = constant_number(*t.lo, module), hi = constant_number(*t.hi, module);
        if (!lo || !hi)
            diags_.error("E0311", t.range, "the bounds of a range must be constant numbers");
        else if (*lo > *hi)
            diags_.error("E0312", t.range, fmt::format("empty range: {} is greater than {}", format_expr(*t.lo), format_expr(*t.hi)));
        else {
            p_.set_bounds(t, {*lo, *hi});
            if (t.kind == ast::TypeKind::integer)
                p_.set_int_bounds(t, {int_bound(*t.lo, *lo, module, false), int_bound(*t.hi, *hi, module, true)});
        }
    }
    return t.optional ? types_.optional(base) : base;
}

void Checker::check_constants_named(const ast::Expr& e, std::uint32_t module) {
    if (e.kind == ast::ExprKind::name)
        for (std::uint32_t i : lookup_all(module, e.name.text))
            if (sym(i).kind == SymbolKind::constant) check_symbol(i);
    for (const ast::ExprPtr& operand : e.operands)
        if (operand) check_constants_named(*operand, module);
}

void Checker::check_range_literal(const ast::Type& t, const ast::Expr& value, std::uint32_t module, const char* what) {
    if (!t.lo || !t.hi) return;
    auto v = constant_number(value, module);
    auto lo = constant_number(*t.lo, module), hi = constant_number(*t.hi, module);
    bool out = v && lo && hi && (*v < *lo || *v > *hi);
    // An int against an int range: exactly, since doubles round past 2^53.
    if (auto i = constant_integer(value, module); i && v && lo && hi && t.kind == ast::TypeKind::integer)
        out = *i < int_bound(*t.lo, *lo, module, false) || *i > int_bound(*t.hi, *hi, module, true);
    if (out)
        diags_.error("E0313", value.range,
                     fmt::format("{} {} is outside its range [{}, {}]", what, format_expr(value), format_expr(*t.lo),
                                 format_expr(*t.hi)));
}

// ---------------------------------------------------------------- constant folding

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
