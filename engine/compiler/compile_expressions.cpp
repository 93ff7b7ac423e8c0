// Lowering expressions: nodes (folded when constant), the types of inputs, names, calls of
// functions and built-ins, reductions, matches and lets.
#include "engine/compiler/compiler_impl.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/rounding.hpp"
#include "engine/reductions/registry.hpp"

namespace ethos::compiler::detail {

NodeId Compiler::constant(Value v, const ast::Expr* origin) {
    Node n;
    n.op = Op::constant;
    n.constant = std::move(v);
    n.origin = origin;
    return g().add(std::move(n));
}

NodeId Compiler::add(Node n) {
    if (n.op == Op::cond && is_constant(n.a)) return g().nodes[n.a].constant.boolean ? n.b : n.c;
    bool foldable = false;
    switch (n.op) {
        case Op::neg: case Op::not_: case Op::field: case Op::bin_field:
            foldable = is_constant(n.a);
            break;
        case Op::add: case Op::sub: case Op::mul: case Op::div: case Op::mod: case Op::eq: case Op::ne:
        case Op::lt: case Op::le: case Op::gt: case Op::ge: case Op::and_: case Op::or_: case Op::coalesce:
        case Op::index:
            foldable = is_constant(n.a) && is_constant(n.b);
            break;
        case Op::native:
            if (builtins::at(n.b).draws) break;   // a draw is made when it runs, never at compile time
            [[fallthrough]];
        case Op::list: case Op::record:
            foldable = std::all_of(n.args.begin(), n.args.end(), [&](NodeId x) { return is_constant(x); });
            break;
        default: break;
    }
    const ast::Expr* origin = n.origin;
    const NodeId id = g().add(std::move(n));
    if (!foldable) return id;
    Evaluator ev(out_, *target_);
    const std::vector<Value> no_inputs;
    const std::vector<double> no_traits;
    ev.begin_decision(no_inputs, no_traits);
    Value v = ev.eval(id);
    if (ev.fault()) return id;
    const Range range = g().nodes[id].range;
    const bool located = g().nodes[id].located;
    g().nodes[id] = Node{};
    g().nodes[id].op = Op::constant;
    g().nodes[id].constant = std::move(v);
    g().nodes[id].origin = origin;
    g().nodes[id].range = range;
    g().nodes[id].located = located;
    return id;
}

NodeId Compiler::node(Op op, const ast::Expr* origin, NodeId a, NodeId b, NodeId c) {
    Node n;
    n.op = op;
    n.origin = origin;
    n.a = a;
    n.b = b;
    n.c = c;
    return add(std::move(n));
}

void Compiler::fail(const std::string& message) {
    if (error_.empty()) error_ = message;
}

void Compiler::describe_types() {
    std::vector<Range> declared(cp_.enums.size());
    for (const check::Symbol& s : cp_.symbols)
        if (s.kind == SymbolKind::enumeration && s.index < declared.size()) declared[s.index] = s.range;
    for (std::size_t i = 0; i < cp_.enums.size(); ++i) {
        const check::EnumInfo& e = cp_.enums[i];
        EnumDesc d{e.name, {}, {}, {}, declared[i]};
        for (const auto& m : e.members) {
            d.members.push_back(m.name);
            d.labels.push_back(m.label);
            d.codes.push_back(m.code);
        }
        out_.enums.push_back(std::move(d));
    }
    for (const check::RecordInfo& r : cp_.records) {
        RecordDesc d{r.name, {}};
        for (const auto& [n, t] : r.fields) d.fields.push_back(n);
        out_.records.push_back(std::move(d));
    }
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i) {
        const check::Symbol& s = cp_.symbols[i];
        if (s.kind == SymbolKind::behaviour) {
            behaviours_[i] = static_cast<std::uint32_t>(out_.behaviours.size());
            out_.behaviours.push_back(s.name);
            out_.short_codes.push_back(s.decl->short_code);
            out_.behaviour_ranges.push_back(s.decl->range);
        }
    }
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i) {
        const check::Symbol& s = cp_.symbols[i];
        if (s.kind != SymbolKind::input) continue;
        inputs_[i] = static_cast<std::uint32_t>(out_.inputs.size());
        out_.inputs.push_back({s.name, input_type(s.type, s.decl->type.get()), s.decl->doc});
    }
}

InputType Compiler::input_type(check::TypeId t, const ast::Type* declared) const {
    const check::TypeTable& types = cp_.types;
    InputType out;
    if (types.is_optional(t)) {
        out = input_type(types.strip_optional(t), declared);
        out.optional = true;
        return out;
    }
    if (declared)
        if (const auto* b = cp_.bounds(*declared)) {
            out.lo = b->first;
            out.hi = b->second;
        }
    if (declared)
        if (const auto* b = cp_.int_bounds(*declared)) {
            out.int_lo = b->first;
            out.int_hi = b->second;
        }
    const check::TypeInfo& i = types.info(t);
    switch (i.kind) {
        case check::TypeKind::number: out.kind = InputType::Kind::number; break;
        case check::TypeKind::integer: out.kind = InputType::Kind::integer; break;
        case check::TypeKind::boolean: out.kind = InputType::Kind::boolean; break;
        case check::TypeKind::string: out.kind = InputType::Kind::string; break;
        case check::TypeKind::behaviour: out.kind = InputType::Kind::behaviour; break;
        case check::TypeKind::enumeration:
            out.kind = InputType::Kind::enumeration;
            out.ref = i.ref;
            break;
        case check::TypeKind::record: {
            out.kind = InputType::Kind::record;
            out.ref = i.ref;
            const ast::Decl* record = record_decl(i.ref);
            const auto& fields = cp_.records[i.ref].fields;
            for (std::size_t f = 0; f < fields.size(); ++f)
                out.parts.push_back(input_type(fields[f].second, record && f < record->fields.size() ? record->fields[f].type.get() : nullptr));
            break;
        }
        case check::TypeKind::list:
            out.kind = InputType::Kind::list;
            out.parts.push_back(input_type(i.element, declared ? declared->element.get() : nullptr));
            break;
        default: out.kind = InputType::Kind::string; break;
    }
    return out;
}

const ast::Decl* Compiler::record_decl(std::uint32_t record) const {
    for (const check::Symbol& s : cp_.symbols)
        if (s.kind == SymbolKind::record && s.index == record) return s.decl;
    return nullptr;
}

const Binding* Compiler::binding(const ast::Expr& e) const { return cp_.binding(e); }

const Binding& Compiler::bound(const Binding* b) {
    if (!b) throw std::out_of_range("internal: the checker left a name unbound");   // as the map's at() did
    return *b;
}

check::TypeId Compiler::type_of(const ast::Expr& e) const { return cp_.type_of(e); }

NodeId Compiler::local(const std::string& name, const ast::Expr* origin) {
    for (auto it = scope_.rbegin(); it != scope_.rend(); ++it)
        if (it->first == name) {
            Node n;
            n.op = Op::local;
            n.slot = it->second;
            n.origin = origin;
            return g().add(std::move(n));
        }
    fail(fmt::format("internal: the local `{}` is not in scope", name));
    return constant(Value::none(), origin);
}

NodeId Compiler::symbol(std::uint32_t index, const ast::Expr* origin) {
    const check::Symbol& s = cp_.symbols[index];
    switch (s.kind) {
        case SymbolKind::input: {
            Node n;
            n.op = Op::input;
            n.a = inputs_.at(index);
            n.origin = origin;
            return g().add(std::move(n));
        }
        case SymbolKind::behaviour: return constant(Value::of_behaviour(behaviours_.at(index)), origin);
        case SymbolKind::constant:
        case SymbolKind::definition: return definition(index);
        default:
            fail(fmt::format("internal: `{}` cannot be evaluated in the governor", s.name));
            return constant(Value::none(), origin);
    }
}

NodeId Compiler::definition(std::uint32_t index) {
    if (auto it = defs_.find(index); it != defs_.end()) return it->second;
    const check::Symbol& s = cp_.symbols[index];
    auto saved = std::move(scope_);
    scope_.clear();
    const NodeId body = expr(*s.decl->value);
    scope_ = std::move(saved);
    if (is_constant(body)) return defs_[index] = body;
    // A const is folded when the program is compiled (docs/language.md); one whose folding
    // faults (1/0, log(-1), an overflow) is an error of the program, not of every decision.
    if (s.kind == SymbolKind::constant) {
        Evaluator ev(out_, *target_);
        const std::vector<Value> no_inputs;
        const std::vector<double> no_traits;
        ev.begin_decision(no_inputs, no_traits);
        (void)ev.eval(body);
        if (const auto& f = ev.fault()) {
            const bool located = f->node != no_node && g().nodes[f->node].located;
            const Range where = located ? g().nodes[f->node].range : s.range;
            if (faults_)
                faults_->push_back({s.name, where, s.range, f->message,
                                    where.file != s.decl->range.file || where.begin < s.decl->range.begin ||
                                        where.end > s.decl->range.end});
            else
                fail(fmt::format("constant `{}` cannot be computed: {} (at {})", s.name, f->message, sources_.position(where)));
        }
    }
    Node n;
    n.op = Op::shared;
    n.a = body;
    n.slot = g().cache_slots++;
    n.per_candidate = s.per_candidate;
    n.text = s.name;
    n.origin = s.decl->value.get();
    return defs_[index] = g().add(std::move(n));
}

NodeId Compiler::inline_call(std::uint32_t fn, const std::vector<NodeId>& args, const ast::Expr* origin) {
    const ast::Decl& d = *cp_.symbols[fn].decl;
    auto saved = std::move(scope_);
    scope_.clear();
    std::vector<std::uint32_t> slots;
    for (const ast::Field& p : d.fields) {
        slots.push_back(new_slot());
        scope_.emplace_back(p.name.text, slots.back());
    }
    NodeId body = expr(*d.value);
    scope_ = std::move(saved);
    for (std::size_t i = args.size(); i-- > 0;) {
        Node n;
        n.op = Op::let;
        n.slot = slots[i];
        n.a = args[i];
        n.b = body;
        n.origin = origin;
        body = g().add(std::move(n));
    }
    return body;
}

std::vector<const ast::Expr*> Compiler::ordered(const ast::Expr& call, const std::vector<std::string>& params) const {
    std::vector<const ast::Expr*> out(params.size(), nullptr);
    std::size_t next = 0;
    for (const ast::Arg& a : call.args) {
        std::size_t slot = next;
        if (a.label) slot = static_cast<std::size_t>(std::find(params.begin(), params.end(), a.label->text) - params.begin());
        else ++next;
        if (slot < out.size()) out[slot] = a.value.get();
    }
    return out;
}

NodeId Compiler::native(std::uint32_t builtin, std::vector<NodeId> args, const ast::Expr* origin, std::string text) {
    Node n;
    n.op = Op::native;
    n.b = builtin;
    n.args = std::move(args);
    n.text = std::move(text);
    n.origin = origin;
    return add(std::move(n));
}

NodeId Compiler::call(const ast::Expr& e) {
    if (const Binding* b = binding(e); b && b->kind == Binding::Kind::symbol &&
                                       (cp_.symbols[b->a].kind == SymbolKind::function ||
                                        cp_.symbols[b->a].kind == SymbolKind::record)) {
        const check::Symbol& s = cp_.symbols[b->a];
        if (s.kind == SymbolKind::function) {
            std::vector<std::string> params;
            for (const ast::Field& f : s.decl->fields) params.push_back(f.name.text);
            std::vector<NodeId> args;
            for (const ast::Expr* a : ordered(e, params)) args.push_back(expr(*a));
            return inline_call(b->a, args, &e);
        }
        // A record: fields in declaration order.
        const check::RecordInfo& r = cp_.records[s.index];
        std::vector<std::string> fields;
        for (const auto& [n, t] : r.fields) fields.push_back(n);
        Node n;
        n.op = Op::record;
        n.b = s.index;
        n.origin = &e;
        for (const ast::Expr* a : ordered(e, fields)) n.args.push_back(expr(*a));
        return add(std::move(n));
    }
    const std::string& f = e.operands[0]->name.text;
    if (auto builtin = builtins::find(f)) return builtin_call(*builtin, e);
    if (world_) return host_call(f, e);
    fail(fmt::format("`{}` cannot be called in the governor half", f));
    return constant(Value::none(), &e);
}

NodeId Compiler::builtin_call(std::uint32_t index, const ast::Expr& e) {
    const builtins::Builtin& b = builtins::at(index);
    std::vector<const ast::Expr*> values;
    if (b.arity == builtins::Arity::named) {
        std::vector<std::string> params;
        for (std::size_t i = 0; i < b.param_count(); ++i) params.emplace_back(b.params[i].name);
        values = ordered(e, params);
    } else {
        for (const ast::Arg& a : e.args) values.push_back(a.value.get());
    }
    std::vector<NodeId> args;
    std::string text;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const builtins::Param* p = i < b.param_count() ? &b.params[i] : nullptr;
        if (p && p->keyword) text = values[i]->name.text;
        else if (i == 0 && b.typing == builtins::Typing::enum_parse && values[i])   // the enum, by its index
            args.push_back(constant(Value::of_int(cp_.types.info(type_of(*values[i])).ref), values[i]));
        else if (values[i]) args.push_back(expr(*values[i]));
        else args.push_back(constant(p && p->fallback ? Value::of_number(*p->fallback) : Value::none(), &e));
    }
    return native(index, std::move(args), &e, std::move(text));
}

NodeId Compiler::reduce(const ast::Expr& e) {
    Node n;
    n.op = Op::reduce;
    n.origin = &e;
    n.b = *reductions::find(e.operands[0]->name.text);   // the checker named only reductions of the table
    n.a = expr(*e.operands[1]);
    n.slot = new_slot();
    scope_.emplace_back(e.name.text, n.slot);
    const NodeId body = expr(*e.operands[2]);
    const NodeId where = e.where ? expr(*e.where) : no_node;
    scope_.pop_back();
    n.args = {body, where};
    return add(std::move(n));
}

Pattern Compiler::pattern(const ast::Pattern& p) {
    Pattern out;
    switch (p.kind) {
        case ast::PatternKind::wildcard: out.kind = Pattern::Kind::wildcard; break;
        case ast::PatternKind::none: out.kind = Pattern::Kind::none; break;
        case ast::PatternKind::literal: {
            out.kind = Pattern::Kind::value;
            const NodeId v = expr(*p.literal);
            out.value = g().nodes[v].constant;
            break;
        }
        case ast::PatternKind::path: {
            out.kind = Pattern::Kind::value;
            const Binding& b = bound(cp_.binding(p));
            out.value = b.kind == Binding::Kind::enum_member ? Value::of_enum(b.a, b.b) : Value::of_behaviour(behaviours_.at(b.a));
            break;
        }
    }
    return out;
}

NodeId Compiler::field(const ast::Expr& e) {
    if (const Binding* b = binding(e)) {
        if (b->kind == Binding::Kind::enum_member) return constant(Value::of_enum(b->a, b->b), &e);
        if (b->kind == Binding::Kind::trait) {
            Node n;
            n.op = Op::trait;
            n.a = b->a;
            if (b->a < cp_.traits.size() && cp_.traits[b->a].enumeration) n.b = *cp_.traits[b->a].enumeration;
            n.origin = &e;
            return g().add(std::move(n));
        }
        if (b->kind == Binding::Kind::symbol) return symbol(b->a, &e);
        if (b->kind == Binding::Kind::agent_var && world_) return world_name(*b, e);
    }
    const NodeId base = expr(*e.operands[0]);
    const check::TypeId t = cp_.types.strip_optional(type_of(*e.operands[0]));
    const check::TypeInfo& info = cp_.types.info(t);
    if (info.kind == check::TypeKind::bin) {
        static const std::map<std::string, NodeId> which{{"index", 0}, {"lo", 1}, {"hi", 2}, {"mid", 3}, {"mass", 4}};
        return node(Op::bin_field, &e, base, which.at(e.name.text));
    }
    if (info.kind == check::TypeKind::record) {
        const auto& fields = cp_.records[info.ref].fields;
        for (std::uint32_t i = 0; i < fields.size(); ++i)
            if (fields[i].first == e.name.text) return node(Op::field, &e, base, i);
    }
    fail(fmt::format("internal: no field `{}`", e.name.text));
    return constant(Value::none(), &e);
}

NodeId Compiler::expr(const ast::Expr& e) {
    if (depth_ >= max_depth) return too_deep(e);
    ++depth_;
    const NodeId n = lower(e);
    --depth_;
    return n;
}

NodeId Compiler::too_deep(const ast::Expr& e) {
    fail(fmt::format("{}: expressions and the definitions and functions they use nest more than {} deep here; "
                     "compute intermediate results in fewer, shallower steps",
                     sources_.position(e.range), max_depth));
    return constant(Value::none(), &e);
}

NodeId Compiler::lower(const ast::Expr& e) {
    switch (e.kind) {
        case ast::ExprKind::integer:
        case ast::ExprKind::number:
        case ast::ExprKind::boolean:
        case ast::ExprKind::none: return lower_literal(e);
        case ast::ExprKind::string: return lower_string(e);
        case ast::ExprKind::name: return lower_name(e);
        case ast::ExprKind::unary:
        case ast::ExprKind::binary:
        case ast::ExprKind::conditional:
        case ast::ExprKind::index: return lower_operator(e);
        case ast::ExprKind::let: return lower_let(e);
        case ast::ExprKind::iterate: return lower_iterate(e);
        case ast::ExprKind::match: return lower_match(e);
        case ast::ExprKind::call: return call(e);
        case ast::ExprKind::reduce: return reduce(e);
        case ast::ExprKind::field: return field(e);
        case ast::ExprKind::list: return lower_list(e);
    }
    return lower_literal(e);
}

NodeId Compiler::lower_literal(const ast::Expr& e) {
    switch (e.kind) {
        case ast::ExprKind::integer: return constant(Value::of_int(e.int_value), &e);
        case ast::ExprKind::number: return constant(Value::of_number(e.number_value), &e);
        case ast::ExprKind::boolean: return constant(Value::of_bool(e.bool_value), &e);
        default: return constant(Value::none(), &e);
    }
}

NodeId Compiler::lower_string(const ast::Expr& e) {
    if (e.parts.empty()) return constant(Value::of_string(""), &e);
    if (e.parts.size() == 1 && !e.parts[0].expr) return constant(Value::of_string(e.parts[0].text), &e);
    std::vector<NodeId> parts;
    for (const ast::StringPart& p : e.parts) parts.push_back(p.expr ? expr(*p.expr) : constant(Value::of_string(p.text), &e));
    return native(builtins::interpolation(), std::move(parts), &e);
}

NodeId Compiler::lower_name(const ast::Expr& e) {
    const Binding* b = binding(e);
    if (!b || b->kind == Binding::Kind::local) return local(e.name.text, &e);
    if (b->kind == Binding::Kind::candidate) {
        Node n;
        n.op = Op::candidate;
        n.origin = &e;
        return g().add(std::move(n));
    }
    if (b->kind == Binding::Kind::symbol) return symbol(b->a, &e);
    if (world_) return world_name(*b, e);
    fail(fmt::format("internal: `{}` is not part of the governor half", e.name.text));
    return constant(Value::none(), &e);
}

NodeId Compiler::lower_operator(const ast::Expr& e) {
    static const std::map<std::string, Op> ops{
        {"+", Op::add}, {"-", Op::sub}, {"*", Op::mul}, {"/", Op::div}, {"%", Op::mod},
        {"==", Op::eq}, {"!=", Op::ne}, {"<", Op::lt},  {"<=", Op::le}, {">", Op::gt},
        {">=", Op::ge}, {"and", Op::and_}, {"or", Op::or_}, {"??", Op::coalesce}};
    switch (e.kind) {
        case ast::ExprKind::unary: return node(e.op == "not" ? Op::not_ : Op::neg, &e, expr(*e.operands[0]));
        case ast::ExprKind::conditional: {
            const NodeId c = expr(*e.operands[0]);
            const NodeId a = expr(*e.operands[1]);
            const NodeId b = expr(*e.operands[2]);
            return node(Op::cond, &e, c, a, b);
        }
        default: {  // binary, index
            const NodeId a = expr(*e.operands[0]);
            const NodeId b = expr(*e.operands[1]);
            // A comparison of two thresholds (trait against trait): the analyses refuse it, here.
            if (e.kind == ast::ExprKind::binary && cp_.types.kind(type_of(*e.operands[0])) == check::TypeKind::threshold &&
                cp_.types.kind(type_of(*e.operands[1])) == check::TypeKind::threshold)
                out_.threshold_pairs.push_back(e.range);
            return node(e.kind == ast::ExprKind::index ? Op::index : ops.at(e.op), &e, a, b);
        }
    }
}

NodeId Compiler::lower_let(const ast::Expr& e) {
    Node n;
    n.op = Op::let;
    n.origin = &e;
    n.a = expr(*e.operands[0]);
    n.slot = new_slot();
    scope_.emplace_back(e.name.text, n.slot);
    n.b = expr(*e.operands[1]);
    scope_.pop_back();
    return add(std::move(n));
}

// The bound is the checker's positive int constant (at most 10^6), kept in c.
NodeId Compiler::lower_iterate(const ast::Expr& e) {
    Node n;
    n.op = Op::iterate;
    n.origin = &e;
    n.a = expr(*e.operands[0]);
    n.c = static_cast<NodeId>(constant_number(*e.operands[1]));
    n.slot = new_slot();
    scope_.emplace_back(e.name.text, n.slot);
    n.b = expr(*e.operands[2]);
    scope_.pop_back();
    return add(std::move(n));
}

NodeId Compiler::lower_match(const ast::Expr& e) {
    Node n;
    n.op = Op::match;
    n.origin = &e;
    n.a = expr(*e.operands[0]);
    std::vector<Arm> arms;
    for (const ast::Arm& arm : e.arms) {
        Arm a;
        for (const ast::Pattern& p : arm.patterns) a.patterns.push_back(pattern(p));
        a.value = expr(*arm.value);
        arms.push_back(std::move(a));
    }
    n.b = static_cast<NodeId>(g().arms.size());
    n.c = static_cast<NodeId>(arms.size());
    for (Arm& a : arms) g().arms.push_back(std::move(a));
    return add(std::move(n));
}

NodeId Compiler::lower_list(const ast::Expr& e) {
    Node n;
    n.op = Op::list;
    n.origin = &e;
    for (const auto& item : e.operands) n.args.push_back(expr(*item));
    return add(std::move(n));
}

}  // namespace ethos::compiler::detail
