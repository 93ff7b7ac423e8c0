// Lowering the governor half to the evaluation graph. The checker has already resolved every name
// (CheckedProgram::bindings), so this pass only builds nodes: it never looks a name up by text.
#include "engine/graph/compiler.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <map>

#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::graph {

std::optional<std::uint32_t> GovernorProgram::behaviour(const std::string& n) const {
    for (std::uint32_t i = 0; i < behaviours.size(); ++i)
        if (behaviours[i] == n) return i;
    return std::nullopt;
}

const CharacterDesc* GovernorProgram::character(const std::string& n) const {
    for (const CharacterDesc& c : characters)
        if (c.name == n) return &c;
    return nullptr;
}

namespace {

using check::Binding;
using check::SymbolKind;

class Compiler {
public:
    Compiler(const check::CheckedProgram& cp, const SourceSet& sources) : cp_(cp), sources_(sources) {}

    Result<GovernorProgram> run(const std::optional<std::string>& name) {
        const check::Symbol* governor = nullptr;
        std::vector<std::string> names;
        for (const check::Symbol& s : cp_.symbols) {
            if (s.kind != SymbolKind::governor) continue;
            names.push_back(s.name);
            if (!name || s.name == *name) governor = governor ? governor : &s;
        }
        if (!governor) {
            if (names.empty()) return Error{"the program declares no governor"};
            return Error{fmt::format("there is no governor named `{}`; the program has {}", name.value_or(""),
                                     fmt::join(names, ", "))};
        }
        if (!name && names.size() > 1) {
            std::vector<std::string> placed;
            for (const check::Symbol& s : cp_.symbols)
                if (s.kind == SymbolKind::governor) placed.push_back(fmt::format("`{}` at {}", s.name, sources_.position(s.range)));
            return Error{fmt::format("the program has several governors ({}); choose one with --governor", fmt::join(placed, ", "))};
        }
        out_.name = governor->name;
        describe_types();
        assemble(*governor);
        if (!error_.empty()) return Error{error_};
        // The graph outlives the AST: keep source ranges, not pointers into the tree.
        for (Node& n : out_.graph.nodes) n.origin = nullptr;
        return std::move(out_);
    }

    // The governor, then every world, scenario, catalogue and table of the program.
    Result<RunProgram> run_all(const std::optional<std::string>& name) {
        auto governor = run(name);
        if (!governor) return governor.error();
        out_ = std::move(governor).value();
        RunProgram out;
        target_ = &out.graph;
        defs_.clear();
        scope_.clear();
        catalogues(out);
        for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
            if (cp_.symbols[i].kind == SymbolKind::world) worlds_[i] = lower_world(out, i);
        for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
            if (cp_.symbols[i].kind == SymbolKind::scenario) lower_scenario(out, i);
        tables(out);
        if (!error_.empty()) return Error{error_};
        for (Node& n : out.graph.nodes) n.origin = nullptr;
        out.governor = std::move(out_);
        return out;
    }

    // Every `const` of the program folded, whether or not a governor uses it.
    std::vector<ConstantFault> fold_constants() {
        std::vector<ConstantFault> faults;
        faults_ = &faults;
        describe_types();
        for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
            if (cp_.symbols[i].kind == SymbolKind::constant) (void)definition(i);
        faults_ = nullptr;
        return faults;
    }

private:
    const check::CheckedProgram& cp_;
    const SourceSet& sources_;
    GovernorProgram out_;
    std::string error_;
    std::vector<ConstantFault>* faults_ = nullptr;   // where fold_constants collects, instead of failing
    std::map<std::uint32_t, NodeId> defs_;         // symbol → its node (shared, or constant)
    std::map<std::uint32_t, std::uint32_t> inputs_, behaviours_;
    std::vector<std::pair<std::string, std::uint32_t>> scope_;   // locals: name → slot

    // The graph being built: the governor's, or the worlds' while the scenario half is lowered.
    Graph* target_ = &out_.graph;
    Graph& g() { return *target_; }

    // ------------------------------------------------ nodes

    NodeId constant(Value v, const ast::Expr* origin = nullptr) {
        Node n;
        n.op = Op::constant;
        n.constant = std::move(v);
        n.origin = origin;
        return g().add(std::move(n));
    }

    bool is_constant(NodeId id) const { return id != no_node && target_->nodes[id].op == Op::constant; }

    // Adds a node, folding it into a constant when it is a pure operation on constants. A fold
    // that would fault is left to run time, where the fault is reported with the decision.
    NodeId add(Node n) {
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
            case Op::list: case Op::record: case Op::native:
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

    NodeId node(Op op, const ast::Expr* origin, NodeId a = no_node, NodeId b = no_node, NodeId c = no_node) {
        Node n;
        n.op = op;
        n.origin = origin;
        n.a = a;
        n.b = b;
        n.c = c;
        return add(std::move(n));
    }

    std::uint32_t new_slot() { return g().local_slots++; }

    void fail(const std::string& message) {
        if (error_.empty()) error_ = message;
    }

    // ------------------------------------------------ types

    void describe_types() {
        for (const check::EnumInfo& e : cp_.enums) {
            EnumDesc d{e.name, {}, {}, {}};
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

    // The type of a value that comes from outside (an input, a world param), with the ranges
    // written in its declaration (`declared`, when there is one) at every level.
    InputType input_type(check::TypeId t, const ast::Type* declared = nullptr) const {
        const check::TypeTable& types = cp_.types;
        InputType out;
        if (types.is_optional(t)) {
            out = input_type(types.strip_optional(t), declared);
            out.optional = true;
            return out;
        }
        if (declared)
            if (auto b = cp_.type_bounds.find(declared); b != cp_.type_bounds.end()) {
                out.lo = b->second.first;
                out.hi = b->second.second;
            }
        if (declared)
            if (auto b = cp_.int_bounds.find(declared); b != cp_.int_bounds.end()) {
                out.int_lo = b->second.first;
                out.int_hi = b->second.second;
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

    const ast::Decl* record_decl(std::uint32_t record) const {
        for (const check::Symbol& s : cp_.symbols)
            if (s.kind == SymbolKind::record && s.index == record) return s.decl;
        return nullptr;
    }

    // ------------------------------------------------ expressions

    const Binding* binding(const ast::Expr& e) const {
        auto it = cp_.bindings.find(&e);
        return it == cp_.bindings.end() ? nullptr : &it->second;
    }

    check::TypeId type_of(const ast::Expr& e) const {
        auto it = cp_.expr_types.find(&e);
        return it == cp_.expr_types.end() ? cp_.types.error() : it->second;
    }

    NodeId local(const std::string& name, const ast::Expr* origin) {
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

    NodeId symbol(std::uint32_t index, const ast::Expr* origin) {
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

    // A def or const: one node however often it is used.
    NodeId definition(std::uint32_t index) {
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

    // A call of a user fn: its body with each parameter bound to a fresh local.
    NodeId inline_call(std::uint32_t fn, const std::vector<NodeId>& args, const ast::Expr* origin) {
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

    // Arguments in parameter order, from positional and named ones.
    std::vector<const ast::Expr*> ordered(const ast::Expr& call, const std::vector<std::string>& params) const {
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

    NodeId native(std::uint32_t builtin, std::vector<NodeId> args, const ast::Expr* origin, std::string text = {}) {
        Node n;
        n.op = Op::native;
        n.b = builtin;
        n.args = std::move(args);
        n.text = std::move(text);
        n.origin = origin;
        return add(std::move(n));
    }

    NodeId call(const ast::Expr& e) {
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

    // A built-in's arguments in its parameters' order, a left-out named one as its default; a
    // keyword argument (a rounding mode, `by: mass`) is kept as the node's text.
    NodeId builtin_call(std::uint32_t index, const ast::Expr& e) {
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
            else if (values[i]) args.push_back(expr(*values[i]));
            else args.push_back(constant(p && p->fallback ? Value::of_number(*p->fallback) : Value::none(), &e));
        }
        return native(index, std::move(args), &e, std::move(text));
    }

    // ------------------------------------------------ the scenario half's names and built-ins

    // Where the world's state lives: params in slots 0 .. n, then each agent's variables.
    struct WorldLayout {
        std::map<std::uint32_t, std::uint32_t> first_slot;   // agent (checker index) → its first var slot
        std::map<std::uint32_t, std::uint32_t> local_index;  // agent (checker index) → index in its world
    };
    const WorldLayout* world_ = nullptr;

    NodeId state(std::uint32_t slot, const ast::Expr* origin) {
        Node n;
        n.op = Op::state;
        n.slot = slot;
        n.origin = origin;
        return g().add(std::move(n));
    }

    NodeId host(HostFn f, std::vector<NodeId> args, const ast::Expr* origin, NodeId a = no_node) {
        Node n;
        n.op = Op::host;
        n.b = static_cast<NodeId>(f);
        n.a = a;
        n.args = std::move(args);
        n.origin = origin;
        return g().add(std::move(n));
    }

    NodeId world_name(const Binding& b, const ast::Expr& e) {
        switch (b.kind) {
            case Binding::Kind::world_param: return state(b.a, &e);
            case Binding::Kind::agent_var: return state(world_->first_slot.at(b.a) + b.b, &e);
            case Binding::Kind::agent: return constant(Value::of_int(world_->local_index.at(b.a)), &e);
            case Binding::Kind::step: return host(HostFn::step, {}, &e);
            default:
                fail(fmt::format("internal: `{}` cannot be evaluated in a world", e.name.text));
                return constant(Value::none(), &e);
        }
    }

    NodeId host_call(const std::string& f, const ast::Expr& e) {
        std::vector<NodeId> args;
        if (f == "decide") {
            // The blackboard in the governor's input order.
            args.assign(out_.inputs.size(), no_node);
            for (const ast::Arg& a : e.args)
                for (std::size_t i = 0; i < out_.inputs.size(); ++i)
                    if (a.label && out_.inputs[i].name == a.label->text) args[i] = expr(*a.value);
            for (NodeId& x : args)
                if (x == no_node) x = constant(Value::none(), &e);
            return host(HostFn::decide, std::move(args), &e);
        }
        static const std::map<std::string, HostFn> fns{
            {"receive", HostFn::receive},   {"send", HostFn::send},         {"note", HostFn::note},
            {"executed", HostFn::executed}, {"recommended", HostFn::recommended}, {"timeline", HostFn::timeline},
            {"behaviour_id", HostFn::behaviour_id}};
        auto it = fns.find(f);
        if (it == fns.end()) {
            fail(fmt::format("`{}` cannot be called here", f));
            return constant(Value::none(), &e);
        }
        NodeId catalogue = no_node;
        if (it->second == HostFn::behaviour_id) {
            if (const Binding* b = binding(e); b && b->kind == Binding::Kind::symbol) catalogue = catalogue_index(b->a);
            return host(HostFn::behaviour_id, {}, &e, catalogue);
        }
        for (const ast::Arg& a : e.args) args.push_back(expr(*a.value));
        return host(it->second, std::move(args), &e);
    }

    std::map<std::uint32_t, std::uint32_t> catalogues_;   // catalogue symbol → index in RunProgram
    NodeId catalogue_index(std::uint32_t symbol) {
        auto it = catalogues_.find(symbol);
        return it == catalogues_.end() ? no_node : it->second;
    }

    NodeId reduce(const ast::Expr& e) {
        static const std::map<std::string, Reducer> reducers{
            {"sum", Reducer::sum},     {"max", Reducer::max},     {"min", Reducer::min},
            {"argmax", Reducer::argmax}, {"argmin", Reducer::argmin}, {"count", Reducer::count},
            {"any", Reducer::any},     {"all", Reducer::all},     {"map", Reducer::map}};
        Node n;
        n.op = Op::reduce;
        n.origin = &e;
        n.b = static_cast<NodeId>(reducers.at(e.operands[0]->name.text));
        n.a = expr(*e.operands[1]);
        n.slot = new_slot();
        scope_.emplace_back(e.name.text, n.slot);
        const NodeId body = expr(*e.operands[2]);
        const NodeId where = e.where ? expr(*e.where) : no_node;
        scope_.pop_back();
        n.args = {body, where};
        return add(std::move(n));
    }

    Pattern pattern(const ast::Pattern& p) {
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
                const Binding& b = cp_.pattern_bindings.at(&p);
                out.value = b.kind == Binding::Kind::enum_member ? Value::of_enum(b.a, b.b) : Value::of_behaviour(behaviours_.at(b.a));
                break;
            }
        }
        return out;
    }

    NodeId field(const ast::Expr& e) {
        if (const Binding* b = binding(e)) {
            if (b->kind == Binding::Kind::enum_member) return constant(Value::of_enum(b->a, b->b), &e);
            if (b->kind == Binding::Kind::trait) {
                Node n;
                n.op = Op::trait;
                n.a = b->a;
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

    // Definitions and functions are lowered where they are first used, so lowering recurses
    // through them: bounded, like the checker, well before the end of the stack. Each level costs
    // the frames of expr(), lower() and one lower_*(), so those are kept small: each kind of
    // expression has its own function (with its own temporaries), never inlined into lower().
    static constexpr std::size_t max_depth = 2000;
    std::size_t depth_ = 0;

    NodeId expr(const ast::Expr& e) {
        if (depth_ >= max_depth) return too_deep(e);
        ++depth_;
        const NodeId n = lower(e);
        --depth_;
        return n;
    }

    [[gnu::noinline]] NodeId too_deep(const ast::Expr& e) {
        fail(fmt::format("{}: expressions and the definitions and functions they use nest more than {} deep here; "
                         "compute intermediate results in fewer, shallower steps",
                         sources_.position(e.range), max_depth));
        return constant(Value::none(), &e);
    }

    NodeId lower(const ast::Expr& e) {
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
            case ast::ExprKind::match: return lower_match(e);
            case ast::ExprKind::call: return call(e);
            case ast::ExprKind::reduce: return reduce(e);
            case ast::ExprKind::field: return field(e);
            case ast::ExprKind::list: return lower_list(e);
        }
        return lower_literal(e);
    }

    [[gnu::noinline]] NodeId lower_literal(const ast::Expr& e) {
        switch (e.kind) {
            case ast::ExprKind::integer: return constant(Value::of_int(e.int_value), &e);
            case ast::ExprKind::number: return constant(Value::of_number(e.number_value), &e);
            case ast::ExprKind::boolean: return constant(Value::of_bool(e.bool_value), &e);
            default: return constant(Value::none(), &e);
        }
    }

    [[gnu::noinline]] NodeId lower_string(const ast::Expr& e) {
        if (e.parts.empty()) return constant(Value::of_string(""), &e);
        if (e.parts.size() == 1 && !e.parts[0].expr) return constant(Value::of_string(e.parts[0].text), &e);
        std::vector<NodeId> parts;
        for (const ast::StringPart& p : e.parts) parts.push_back(p.expr ? expr(*p.expr) : constant(Value::of_string(p.text), &e));
        return native(builtins::interpolation(), std::move(parts), &e);
    }

    [[gnu::noinline]] NodeId lower_name(const ast::Expr& e) {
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

    [[gnu::noinline]] NodeId lower_operator(const ast::Expr& e) {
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
                return node(e.kind == ast::ExprKind::index ? Op::index : ops.at(e.op), &e, a, b);
            }
        }
    }

    [[gnu::noinline]] NodeId lower_let(const ast::Expr& e) {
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

    [[gnu::noinline]] NodeId lower_match(const ast::Expr& e) {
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

    [[gnu::noinline]] NodeId lower_list(const ast::Expr& e) {
        Node n;
        n.op = Op::list;
        n.origin = &e;
        for (const auto& item : e.operands) n.args.push_back(expr(*item));
        return add(std::move(n));
    }

    // ------------------------------------------------ the governor

    const ast::Property* property(const ast::Decl& d, const char* key) const {
        for (const ast::Property& p : d.properties)
            if (p.key.text == key) return &p;
        return nullptr;
    }

    std::uint32_t symbol_named(const ast::Expr& e) const { return cp_.bindings.at(&e).a; }

    std::optional<std::uint32_t> find_symbol(SymbolKind kind, const std::string& name) const {
        for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
            if (cp_.symbols[i].kind == kind && cp_.symbols[i].name == name) return i;
        return std::nullopt;
    }

    double constant_number(const ast::Expr& e) {
        auto saved = std::move(scope_);
        scope_.clear();
        const NodeId n = expr(e);
        scope_ = std::move(saved);
        if (!is_constant(n) || !g().nodes[n].constant.is_numeric()) {
            fail("internal: a constant number was expected");
            return 0;
        }
        return g().nodes[n].constant.as_double();
    }

    std::string string_property(const ast::Decl& d, const char* key, std::string fallback) {
        const ast::Property* p = property(d, key);
        if (!p) return fallback;
        const NodeId n = expr(*p->value);
        return is_constant(n) ? g().nodes[n].constant.text : fallback;
    }

    void assemble(const check::Symbol& governor) {
        const ast::Decl& gd = *governor.decl;
        // Traits and characters.
        for (const check::Symbol& s : cp_.symbols) {
            if (s.kind != SymbolKind::traits) continue;
            for (const ast::Field& f : s.decl->fields)
                out_.traits.push_back({f.name.text, f.type->lo ? constant_number(*f.type->lo) : 0.0,
                                       f.type->hi ? constant_number(*f.type->hi) : 0.0, f.type->kind == ast::TypeKind::integer});
        }
        for (const check::Symbol& s : cp_.symbols) {
            if (s.kind != SymbolKind::character) continue;
            CharacterDesc c{s.name, s.decl->doc, std::vector<double>(out_.traits.size(), 0.0), s.decl->range};
            for (const ast::Property& p : s.decl->properties)
                for (std::size_t t = 0; t < out_.traits.size(); ++t)
                    if (out_.traits[t].name == p.key.text) c.traits[t] = constant_number(*p.value);
            out_.characters.push_back(std::move(c));
        }
        // Rules, ascending by id.
        std::vector<std::uint32_t> rules;
        for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
            if (cp_.symbols[i].kind == SymbolKind::rule) rules.push_back(i);
        std::sort(rules.begin(), rules.end(),
                  [&](std::uint32_t a, std::uint32_t b) { return cp_.symbols[a].decl->rule_id < cp_.symbols[b].decl->rule_id; });
        for (std::uint32_t r : rules) {
            const ast::Decl& d = *cp_.symbols[r].decl;
            RuleDesc rule;
            rule.id = d.rule_id;
            rule.text = d.doc;
            rule.range = d.range;
            rule.require = d.rule_mode == ast::RuleMode::require;
            rule.listed.assign(out_.behaviours.size(), false);
            for (const ast::Name& n : d.names)
                if (auto b = out_.behaviour(n.text)) rule.listed[*b] = true;
            if (d.value) rule.when = expr(*d.value);
            out_.rules.push_back(std::move(rule));
        }
        // Values, with their thresholds as functions of their traits.
        const ast::Property* values = property(gd, "values");
        const std::uint32_t pos_fn = symbol_named(*property(gd, "positive_threshold")->value);
        const std::uint32_t neg_fn = symbol_named(*property(gd, "negative_threshold")->value);
        for (const auto& item : values->value->operands) {
            const ast::Decl& vd = *cp_.symbols[symbol_named(*item)].decl;
            ValueDesc v;
            v.name = vd.name.text;
            const std::string trait = property(vd, "trait")->value->name.text;
            for (std::uint32_t t = 0; t < out_.traits.size(); ++t)
                if (out_.traits[t].name == trait) v.trait = t;
            v.utility = expr(*property(vd, "utility")->value);
            Node tn;
            tn.op = Op::trait;
            tn.a = v.trait;
            const NodeId trait_node = g().add(std::move(tn));
            v.positive = inline_call(pos_fn, {trait_node}, nullptr);
            v.negative = inline_call(neg_fn, {trait_node}, nullptr);
            out_.values.push_back(std::move(v));
        }
        out_.risk = expr(*property(gd, "risk")->value);
        out_.risk_threshold = expr(*property(gd, "risk_threshold")->value);
        if (const ast::Property* p = property(gd, "prefer"))
            for (const auto& item : p->value->operands) out_.prefer.push_back(behaviours_.at(symbol_named(*item)));
        if (const ast::Property* p = property(gd, "trace"))
            for (const auto& item : p->value->operands) out_.recorded.push_back({item->name.text, definition(symbol_named(*item))});
        knowledge(*cp_.symbols[symbol_named(*property(gd, "knowledge")->value)].decl);
        for (const ValueDesc& v : out_.values) out_.knowledge.schema.intentions.push_back(v.name);
        evaluator(static_cast<std::uint32_t>(&governor - cp_.symbols.data()));
        if (error_.empty()) explanations(*cp_.symbols[symbol_named(*property(gd, "explanations")->value)].decl);
    }

    // The evaluator's call over a local the governor sets to each candidate's assessment, and the
    // thresholds it may compare with, in the order of ThresholdDesc.
    void evaluator(std::uint32_t governor) {
        const check::EvaluatorInfo* info = nullptr;
        for (const check::EvaluatorInfo& e : cp_.evaluators)
            if (e.governor == governor) info = &e;
        if (!info) {
            fail(fmt::format("governor `{}` has no evaluator", cp_.symbols[governor].name));
            return;
        }
        EvaluatorDesc& e = out_.evaluator;
        e.name = cp_.symbols[info->function].name;
        e.shape = *info;
        e.assessment_slot = new_slot();
        Node a;
        a.op = Op::local;
        a.slot = e.assessment_slot;
        e.verdict = inline_call(info->function, {g().add(std::move(a))}, nullptr);
        for (std::uint32_t i = 0; i < out_.values.size(); ++i) {
            e.thresholds.push_back({ThresholdDesc::Kind::positive, i, out_.values[i].positive});
            e.thresholds.push_back({ThresholdDesc::Kind::negative, i, out_.values[i].negative});
        }
        e.thresholds.push_back({ThresholdDesc::Kind::risk, 0, out_.risk_threshold});
    }

    void knowledge(const ast::Decl& d) {
        KnowledgeDesc& k = out_.knowledge;
        k.name = d.name.text;
        k.range = d.range;
        const std::string source = string_property(d, "source", "");
        const std::filesystem::path base = std::filesystem::path(sources_.file(d.range.file).path()).parent_path();
        k.source = (base / source).lexically_normal().string();
        k.schema.id_column = string_property(d, "id", "case_id");
        k.schema.label_column = string_property(d, "label", "acceptability");
        k.schema.intention_column = string_property(d, "intention", "intention");
        if (const ast::Property* p = property(d, "k")) k.schema.k = static_cast<std::size_t>(constant_number(*p->value));
        if (const ast::Property* p = property(d, "accept_ties")) {
            const NodeId n = expr(*p->value);
            k.schema.accept_ties = g().nodes[n].constant.boolean;
        }
        if (const ast::Property* p = property(d, "pandas_floats")) {
            const NodeId n = expr(*p->value);
            k.schema.pandas_json_floats = g().nodes[n].constant.boolean;
        }
        const std::string partition = string_property(d, "partition", "");
        for (const ast::Feature& f : d.features) {
            kb::Feature feature;
            feature.name = f.name.text;
            feature.kind = kb::kind_named(f.kind.text).value_or(kb::Kind::ignored);   // the checker refuses other names
            if (f.transform) {
                feature.transform = kb::transform_named(f.transform->text).value_or(kb::Transform::raw);
                if (!f.transform_args.empty()) {
                    const auto& names = kb::entry(feature.transform).params;
                    std::array<double, 3> pinned{0, 0, 0};
                    for (const ast::Arg& a : f.transform_args)
                        for (std::size_t i = 0; i < names.size(); ++i)
                            if (a.label && a.label->text == names[i]) pinned[i] = constant_number(*a.value);
                    feature.pinned = pinned;
                }
            }
            if (feature.name == partition) k.schema.partition = k.schema.features.size();
            k.schema.features.push_back(feature);
            k.queries.push_back(expr(*f.query));
        }
        if (const ast::Property* p = property(d, "weight")) {
            k.distance_slot = new_slot();
            scope_.emplace_back("distance", k.distance_slot);
            k.weight = expr(*p->value);
            scope_.pop_back();
        }
    }

    // ------------------------------------------------ the scenario half

    std::map<std::uint32_t, std::uint32_t> worlds_;   // world symbol → index in RunProgram
    std::vector<WorldLayout> layouts_;
    std::uint32_t current_agent_ = 0;                  // checker index of the agent being lowered

    std::uint32_t lower_world(RunProgram& out, std::uint32_t symbol) {
        const ast::Decl& d = *cp_.symbols[symbol].decl;
        WorldProgram w;
        w.name = d.name.text;
        WorldLayout layout;
        for (std::size_t i = 0; i < d.params.size(); ++i) {
            const ast::Param& p = d.params[i];
            ParamDesc desc;
            desc.name = p.name.text;
            desc.type = input_type(cp_.world_params.at(symbol).at(i), p.type.get());
            w.params.push_back(std::move(desc));
        }
        std::uint32_t slot = static_cast<std::uint32_t>(w.params.size());
        std::vector<std::uint32_t> agents;   // checker indices, in declaration order
        for (std::uint32_t a = 0; a < cp_.agents.size(); ++a)
            if (cp_.agents[a].world == symbol) agents.push_back(a);
        for (std::uint32_t i = 0; i < agents.size(); ++i) {
            layout.local_index[agents[i]] = i;
            layout.first_slot[agents[i]] = slot;
            slot += static_cast<std::uint32_t>(cp_.agents[agents[i]].vars.size());
        }
        w.state_slots = slot;
        layouts_.push_back(std::move(layout));
        world_ = &layouts_.back();
        for (std::size_t i = 0; i < d.params.size(); ++i) w.params[i].default_value = expr(*d.param_defaults[i]);
        w.steps = d.steps ? static_cast<std::int64_t>(constant_number(*d.steps)) : 1;
        for (std::uint32_t i = 0; i < agents.size(); ++i) {
            const ast::Agent& a = d.agents[i];
            current_agent_ = agents[i];
            AgentProgram ap;
            ap.name = a.name.text;
            ap.id = a.id;
            ap.sink = a.sink;
            ap.receives = a.receives != nullptr;
            ap.first_slot = world_->first_slot.at(agents[i]);
            for (const ast::Var& v : a.vars) {
                ap.vars.push_back(v.name.text);
                ap.inits.push_back(expr(*v.init));
            }
            ap.on_behaviour.assign(out_.behaviours.size(), std::nullopt);
            for (const ast::Handler& h : a.handlers) {
                const std::uint32_t block = lower_block(out, h.body);
                if (h.event.text == "step") ap.on_step = block;
                else if (auto b = out_.behaviour(h.event.text)) ap.on_behaviour[*b] = block;
            }
            w.agents.push_back(std::move(ap));
        }
        world_ = nullptr;
        out.worlds.push_back(std::move(w));
        return static_cast<std::uint32_t>(out.worlds.size() - 1);
    }

    std::uint32_t lower_block(RunProgram& out, const std::vector<ast::StmtPtr>& body) {
        const std::uint32_t index = static_cast<std::uint32_t>(out.blocks.size());
        out.blocks.emplace_back();
        const std::size_t scope = scope_.size();
        std::vector<Stmt> stmts;
        for (const ast::StmtPtr& s : body) stmts.push_back(lower_stmt(out, *s));
        scope_.resize(scope);
        out.blocks[index].stmts = std::move(stmts);
        return index;
    }

    Stmt lower_stmt(RunProgram& out, const ast::Stmt& s) {
        Stmt st;
        st.range = s.range;
        switch (s.kind) {
            case ast::StmtKind::let:
                st.kind = Stmt::Kind::let;
                st.value = expr(*s.value);
                st.slot = new_slot();
                scope_.emplace_back(s.name.text, st.slot);
                break;
            case ast::StmtKind::assign: lower_assign(st, s); break;
            case ast::StmtKind::if_:
                st.kind = Stmt::Kind::if_;
                for (const ast::Branch& b : s.branches)
                    st.branches.emplace_back(b.condition ? expr(*b.condition) : no_node, lower_block(out, b.body));
                break;
            case ast::StmtKind::for_:
                st.kind = Stmt::Kind::for_;
                st.value = expr(*s.value);
                st.slot = new_slot();
                scope_.emplace_back(s.name.text, st.slot);
                st.body = lower_block(out, s.body);
                scope_.pop_back();
                break;
            case ast::StmtKind::propose:
                st.kind = Stmt::Kind::propose;
                st.value = expr(*s.value);
                break;
            case ast::StmtKind::expr:
                st.kind = Stmt::Kind::eval;
                st.value = expr(*s.value);
                break;
        }
        return st;
    }

    // `a.b.c op= v`: the state slot of `a`, the field path, and the new value (the read-modify-
    // write of `+=` and `-=` is ordinary arithmetic on the current value).
    void lower_assign(Stmt& st, const ast::Stmt& s) {
        st.kind = Stmt::Kind::assign;
        const check::AgentInfo& agent = cp_.agents[current_agent_];
        std::uint32_t var = 0;
        while (var < agent.vars.size() && agent.vars[var].name != s.place[0].text) ++var;
        st.slot = world_->first_slot.at(current_agent_) + var;
        check::TypeId t = agent.vars[var].type;
        NodeId current = state(st.slot, nullptr);
        for (std::size_t i = 1; i < s.place.size(); ++i) {
            const check::RecordInfo& r = cp_.records[cp_.types.info(cp_.types.strip_optional(t)).ref];
            std::uint32_t f = 0;
            while (f < r.fields.size() && r.fields[f].first != s.place[i].text) ++f;
            st.path.push_back(f);
            current = node(Op::field, nullptr, current, f);
            t = r.fields[f].second;
        }
        const NodeId v = expr(*s.value);
        st.op = s.op == "+=" ? Stmt::Assign::add : s.op == "-=" ? Stmt::Assign::sub : Stmt::Assign::set;
        if (st.op == Stmt::Assign::set) {
            st.value = v;
        } else {
            Node n;
            n.op = st.op == Stmt::Assign::add ? Op::add : Op::sub;
            n.a = current;
            n.b = v;
            n.origin = s.value.get();
            st.value = g().add(std::move(n));
        }
    }

    void lower_scenario(RunProgram& out, std::uint32_t symbol) {
        const check::Symbol& sym = cp_.symbols[symbol];
        const ast::Decl& d = *sym.decl;
        ScenarioDesc sc;
        sc.name = sym.name;
        sc.doc = d.doc;
        sc.range = d.range;
        const ast::Decl* world = nullptr;
        for (const ast::ScenarioItem& item : d.items)
            if (item.kind == ast::ScenarioItemKind::world)
                for (const auto& [ws, wi] : worlds_)
                    if (cp_.symbols[ws].name == item.name.text) {
                        sc.world = wi;
                        world = cp_.symbols[ws].decl;
                    }
        if (!world) {
            fail(fmt::format("scenario `{}` names no world", sym.name));
            return;
        }
        world_ = &layouts_[sc.world];
        const WorldProgram& w = out.worlds[sc.world];
        for (const ast::ScenarioItem& item : d.items) {
            switch (item.kind) {
                case ast::ScenarioItemKind::policy: sc.policy = item.text; break;
                case ast::ScenarioItemKind::character: sc.character = item.name.text; break;
                case ast::ScenarioItemKind::steps: sc.steps = static_cast<std::int64_t>(constant_number(*item.value)); break;
                case ast::ScenarioItemKind::set: {
                    bool found = false;
                    for (std::uint32_t p = 0; p < w.params.size(); ++p)
                        if (w.params[p].name == item.name.text) {
                            sc.param_sets.emplace_back(p, expr(*item.value));
                            found = true;
                        }
                    for (std::uint32_t t = 0; !found && t < out_.traits.size(); ++t)
                        if (out_.traits[t].name == item.name.text) sc.trait_sets.emplace_back(t, expr(*item.value));
                    break;
                }
                case ast::ScenarioItemKind::expect: {
                    ExpectDesc x;
                    x.range = item.value->range;
                    x.text = std::string(sources_.file(item.value->range.file).text().substr(
                        item.value->range.begin, item.value->range.end - item.value->range.begin));
                    x.check = expr(*item.value);
                    // A comparison left for run time shows its two sides when it fails.
                    const Node& n = g().nodes[x.check];
                    if (n.op == Op::eq || n.op == Op::ne || n.op == Op::lt || n.op == Op::le || n.op == Op::gt || n.op == Op::ge) {
                        x.lhs = n.a;
                        x.rhs = n.b;
                    }
                    sc.expects.push_back(std::move(x));
                    break;
                }
                default: break;
            }
        }
        world_ = nullptr;
        scenarios_[symbol] = static_cast<std::uint32_t>(out.scenarios.size());
        out.scenarios.push_back(std::move(sc));
    }

    std::map<std::uint32_t, std::uint32_t> scenarios_;   // scenario symbol → index in RunProgram

    void catalogues(RunProgram& out) {
        for (const check::CatalogueInfo& c : cp_.catalogues) {
            catalogues_[c.symbol] = static_cast<std::uint32_t>(out.catalogues.size());
            out.catalogues.push_back({cp_.symbols[c.symbol].name, cp_.symbols[c.symbol].decl->doc, c});
        }
    }

    void tables(RunProgram& out) {
        for (const check::TableInfo& t : cp_.tables) {
            TableDesc d;
            d.name = cp_.symbols[t.symbol].name;
            d.doc = cp_.symbols[t.symbol].decl->doc;
            d.range = cp_.symbols[t.symbol].decl->range;
            d.catalogue = catalogues_.at(t.catalogue);
            for (std::uint32_t s : t.scenarios) d.scenarios.push_back(scenarios_.at(s));
            d.characters = t.characters;
            out.tables.push_back(std::move(d));
        }
    }

    void explanations(const ast::Decl& d) {
        ExplanationDesc& x = out_.explanations;
        const std::pair<const char*, std::uint32_t*> locals[] = {
            {"action", &x.action_slot},       {"desirability", &x.desirability_slot}, {"rules", &x.rules_slot},
            {"intentions", &x.intentions_slot}, {"others", &x.others_slot},           {"cases", &x.cases_slot},
            {"distances", &x.distances_slot}, {"no_case", &x.no_case_slot}};
        for (const auto& [name, slot] : locals) {
            *slot = new_slot();
            scope_.emplace_back(name, *slot);
        }
        for (const std::string& outcome : out_.enums[out_.evaluator.shape.outcome_enum].members) {
            x.templates.push_back(constant(Value::of_string("")));
            for (const ast::Property& p : d.properties)
                if (p.key.text == outcome) x.templates.back() = expr(*p.value);
        }
        scope_.resize(scope_.size() - std::size(locals));
    }
};

}  // namespace

Result<GovernorProgram> compile_governor(const check::CheckedProgram& program, const SourceSet& sources,
                                         const std::optional<std::string>& name) {
    return Compiler(program, sources).run(name);
}

std::vector<ConstantFault> fold_constants(const check::CheckedProgram& program, const SourceSet& sources) {
    return Compiler(program, sources).fold_constants();
}

Result<RunProgram> compile_run(const check::CheckedProgram& program, const SourceSet& sources,
                               const std::optional<std::string>& name) {
    return Compiler(program, sources).run_all(name);
}

std::string dump_graph(const GovernorProgram& program, const SourceSet& sources) {
    static const char* ops[] = {"constant", "input", "candidate", "trait", "local", "shared", "neg", "not", "add", "sub",
                                "mul",      "div",   "mod",       "eq",    "ne",    "lt",     "le",  "gt",  "ge",  "and",
                                "or",       "coalesce", "cond",   "let",   "match", "field",  "bin_field", "index", "list",
                                "record",   "native", "reduce", "state", "host"};
    std::string out;
    Evaluator shower(program);
    for (NodeId i = 0; i < program.graph.nodes.size(); ++i) {
        const Node& n = program.graph.nodes[i];
        out += fmt::format("%{} = {}", i, ops[static_cast<int>(n.op)]);
        if (n.op == Op::constant) {
            // Appended, not `" " + temporary`: g++ 12 at -O3 reports a false -Wrestrict in std::string::insert.
            out += ' ';
            out += n.constant.kind == Kind::string ? fmt::format("{:?}", n.constant.text) : shower.to_text(n.constant);
        }
        for (NodeId x : {n.a, n.b, n.c})
            if (x != no_node && n.op != Op::input && n.op != Op::trait && n.op != Op::field && n.op != Op::bin_field &&
                n.op != Op::native && n.op != Op::reduce && n.op != Op::match && n.op != Op::record)
                out += fmt::format(" %{}", x);
        if (n.op == Op::input) out += " " + program.inputs[n.a].name;
        if (n.op == Op::trait) out += " " + program.traits[n.a].name;
        if (n.op == Op::field || n.op == Op::bin_field) out += fmt::format(" %{} .{}", n.a, n.b);
        if (n.op == Op::match) out += fmt::format(" %{} arms {}", n.a, n.c);
        if (n.op == Op::reduce) out += fmt::format(" %{}", n.a);
        for (NodeId x : n.args)
            if (x != no_node) out += fmt::format(" %{}", x);
        if (n.op == Op::local || n.op == Op::let || n.op == Op::reduce) out += fmt::format(" slot {}", n.slot);
        if (n.op == Op::shared) out += fmt::format(" {} per {}", n.text, n.per_candidate ? "candidate" : "decision");
        if (n.located) {
            const SourceFile& f = sources.file(n.range.file);
            const LineCol lc = f.line_col(n.range.begin);
            out += fmt::format("  @{}:{}:{}", f.path(), lc.line, lc.column);
        }
        out += "\n";
    }
    return out;
}

}  // namespace ethos::graph
