// Lowering the scenario half: worlds (their state, host calls and statements), scenarios,
// catalogues and tables.
#include "engine/compiler/compiler_impl.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::compiler::detail {

double Compiler::constant_number(const ast::Expr& e) {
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

NodeId Compiler::state(std::uint32_t slot, const ast::Expr* origin) {
    Node n;
    n.op = Op::state;
    n.slot = slot;
    n.origin = origin;
    return g().add(std::move(n));
}

NodeId Compiler::host(HostFn f, std::vector<NodeId> args, const ast::Expr* origin, NodeId a) {
    Node n;
    n.op = Op::host;
    n.b = static_cast<NodeId>(f);
    n.a = a;
    n.args = std::move(args);
    n.origin = origin;
    return g().add(std::move(n));
}

NodeId Compiler::world_name(const Binding& b, const ast::Expr& e) {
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

NodeId Compiler::host_call(const std::string& f, const ast::Expr& e) {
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
        {"behaviour_id", HostFn::behaviour_id}, {"last_recommended", HostFn::last_recommended},
        {"last_desirability", HostFn::last_desirability}, {"last_acceptable", HostFn::last_acceptable},
        {"last_verdict", HostFn::last_verdict}};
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

NodeId Compiler::catalogue_index(std::uint32_t symbol) {
    auto it = catalogues_.find(symbol);
    return it == catalogues_.end() ? no_node : it->second;
}

std::uint32_t Compiler::lower_world(RunProgram& out, std::uint32_t symbol) {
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

std::uint32_t Compiler::lower_block(RunProgram& out, const std::vector<ast::StmtPtr>& body) {
    const std::uint32_t index = static_cast<std::uint32_t>(out.blocks.size());
    out.blocks.emplace_back();
    const std::size_t scope = scope_.size();
    std::vector<Stmt> stmts;
    for (const ast::StmtPtr& s : body) stmts.push_back(lower_stmt(out, *s));
    scope_.resize(scope);
    out.blocks[index].stmts = std::move(stmts);
    return index;
}

Stmt Compiler::lower_stmt(RunProgram& out, const ast::Stmt& s) {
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
        case ast::StmtKind::end:
            st.kind = Stmt::Kind::end;
            st.value = expr(*s.value);
            break;
    }
    return st;
}

void Compiler::lower_assign(Stmt& st, const ast::Stmt& s) {
    st.kind = Stmt::Kind::assign;
    const check::AgentInfo& agent = cp_.agents[current_agent_];
    std::uint32_t var = 0;
    while (var < agent.vars.size() && agent.vars[var].name != s.place[0].text) ++var;
    st.slot = world_->first_slot.at(current_agent_) + var;
    check::TypeId t = agent.vars[var].type;
    for (std::size_t i = 1; i < s.place.size(); ++i) {
        if (i < s.place_index.size() && s.place_index[i]) {   // `[i]`: an element of a list
            st.path.push_back(0);
            st.path_index.push_back(expr(*s.place_index[i]));
            t = cp_.types.info(cp_.types.strip_optional(t)).element;
            continue;
        }
        const check::RecordInfo& r = cp_.records[cp_.types.info(cp_.types.strip_optional(t)).ref];
        std::uint32_t f = 0;
        while (f < r.fields.size() && r.fields[f].first != s.place[i].text) ++f;
        st.path.push_back(f);
        st.path_index.push_back(no_node);
        t = r.fields[f].second;
    }
    const NodeId v = expr(*s.value);
    st.op = s.op == "+=" ? Stmt::Assign::add : s.op == "-=" ? Stmt::Assign::sub : Stmt::Assign::set;
    if (st.op == Stmt::Assign::set) {
        st.value = v;
    } else {
        // The place's value now, read once by the interpreter (its indices evaluated once) into a local.
        st.current = new_slot();
        Node current;
        current.op = Op::local;
        current.slot = st.current;
        const NodeId read = g().add(std::move(current));
        Node n;
        n.op = st.op == Stmt::Assign::add ? Op::add : Op::sub;
        n.a = read;
        n.b = v;
        n.origin = s.value.get();
        st.value = g().add(std::move(n));
    }
}

void Compiler::lower_scenario(RunProgram& out, std::uint32_t symbol) {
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
            case ast::ScenarioItemKind::seed: sc.seed = expr(*item.value); break;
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

void Compiler::catalogues(RunProgram& out) {
    for (const check::CatalogueInfo& c : cp_.catalogues) {
        catalogues_[c.symbol] = static_cast<std::uint32_t>(out.catalogues.size());
        out.catalogues.push_back({cp_.symbols[c.symbol].name, cp_.symbols[c.symbol].decl->doc, c});
    }
}

void Compiler::tables(RunProgram& out) {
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

}  // namespace ethos::compiler::detail
