#include "engine/scenario/interpreter.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <memory>

#include "engine/governor/request.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/python_random.hpp"
#include "engine/scenario/timeline.hpp"

namespace ethos::scenario {

using graph::HostFn;
using graph::Kind;
using graph::NodeId;
using scenario::Stmt;
using graph::Value;

namespace {

// A copy of `root` with the field or element at `at[i..]` replaced by `v`. Records and lists are values.
Value with_part(const Value& root, const std::vector<std::size_t>& at, std::size_t i, Value v) {
    if (i == at.size()) return v;
    std::vector<Value> items = *root.items;
    items[at[i]] = with_part(items[at[i]], at, i + 1, std::move(v));
    Value out = Value::of_list(std::move(items), root.kind);
    out.ref = root.ref;
    return out;
}

}  // namespace

struct Interpreter::Impl final : graph::Host {
    const scenario::RunProgram& run;
    governor::Workspace& gov;
    const governor::Program& program;
    graph::Evaluator eval;
    // The run's random generator (CPython's), reseeded at the start of each run that has a seed.
    std::optional<num::PythonRandom> random;
    // The run's seed as CPython keys it (none without a seed), from which each decision's
    // tie-break generator is seeded (num::step_key with the step).
    std::optional<std::vector<std::uint32_t>> seed_key;

    // The run in progress.
    const scenario::WorldProgram* world = nullptr;
    const Setup* setup = nullptr;
    Trace* trace = nullptr;
    std::vector<Value> state;
    std::vector<std::vector<Value>> mailboxes;
    std::vector<std::uint32_t> proposed;
    std::uint32_t agent = 0;
    std::int64_t step = 0;
    bool stopped = false;

    Impl(const scenario::RunProgram& r, governor::Workspace& g)
        : run(r), gov(g), program(g.program()), eval(g.program(), r.graph) {
        eval.attach_world(&state, this);
        static const std::vector<Value> no_inputs;
        static const std::vector<double> no_traits;
        eval.begin_decision(no_inputs, no_traits);
    }

    // ------------------------------------------------ evaluation with faults that stop the run

    std::optional<Value> value(NodeId id) {
        Value v = eval.eval(id);
        if (const auto& f = eval.fault()) {
            stop(f->message, f->node);
            return std::nullopt;
        }
        if (stopped) return std::nullopt;
        return v;
    }

    void stop(const std::string& message, NodeId node) {
        if (stopped) return;
        stopped = true;
        RunFault f;
        f.message = message;
        f.step = step;
        if (node != graph::no_node && run.graph.nodes[node].located) {
            f.where = run.graph.nodes[node].range;
            f.located = true;
        }
        trace->fault = std::move(f);
    }

    // ------------------------------------------------ statements

    bool exec(std::uint32_t block) {
        for (const Stmt& s : run.blocks[block].stmts) {
            if (stopped) return false;
            if (!spend(s.value)) return false;
            switch (s.kind) {
                case Stmt::Kind::eval:
                    if (!value(s.value)) return false;
                    break;
                case Stmt::Kind::let: {
                    auto v = value(s.value);
                    if (!v) return false;
                    eval.set_local(s.slot, std::move(*v));
                    break;
                }
                case Stmt::Kind::assign:
                    if (!assign(s)) return false;
                    break;
                case Stmt::Kind::if_:
                    for (const auto& [condition, body] : s.branches) {
                        bool taken = true;
                        if (condition != graph::no_node) {
                            auto c = value(condition);
                            if (!c) return false;
                            taken = c->boolean;
                        }
                        if (taken) {
                            if (!exec(body)) return false;
                            break;
                        }
                    }
                    break;
                case Stmt::Kind::for_: {
                    auto list = value(s.value);
                    if (!list) return false;
                    for (const Value& item : *list->items) {
                        if (!spend(s.value)) return false;   // an iteration costs, even of an empty body
                        eval.set_local(s.slot, item);
                        if (!exec(s.body)) return false;
                    }
                    break;
                }
                case Stmt::Kind::propose: {
                    auto b = value(s.value);
                    if (!b) return false;
                    if (proposed.size() >= max_per_step) {
                        stop(fmt::format("more than {} behaviours proposed for one decision", max_per_step), s.value);
                        return false;
                    }
                    proposed.push_back(b->ref);
                    break;
                }
                case Stmt::Kind::end: {
                    auto reason = value(s.value);
                    if (!reason) return false;
                    if (!keep(reason->text, s.value)) {
                        stop(eval.fault()->message, eval.fault()->node);
                        return false;
                    }
                    EpisodeEnd e;
                    e.reason = std::move(reason->text);
                    e.step = step;
                    e.agent = agent;
                    e.where = s.range;
                    trace->ended = std::move(e);
                    stopped = true;   // at once: nothing more of this step runs, and no later step
                    return false;
                }
            }
        }
        return !stopped;
    }

    // `place = v`, `place += v`, `place -= v`. As in Python, `=` evaluates the value before the
    // place's indices; `+=` and `-=` the indices (once), then the value.
    bool assign(const Stmt& s) {
        std::optional<Value> v;
        if (s.op == Stmt::Assign::set && !(v = value(s.value))) return false;
        std::vector<std::size_t> at(s.path.size());
        const Value* part = &state[s.slot];
        for (std::size_t i = 0; i < s.path.size(); ++i) {
            at[i] = s.path[i];
            if (i < s.path_index.size() && s.path_index[i] != graph::no_node) {
                auto index = value(s.path_index[i]);
                if (!index) return false;
                const auto size = static_cast<std::int64_t>(part->items->size());
                const std::int64_t k = index->integer < 0 ? index->integer + size : index->integer;
                if (k < 0 || k >= size) {
                    stop(fmt::format("index {} is out of range for a list of {}", index->integer, size), s.path_index[i]);
                    return false;
                }
                at[i] = static_cast<std::size_t>(k);
            }
            part = &(*part->items)[at[i]];
        }
        if (s.op != Stmt::Assign::set) {
            eval.set_local(s.current, *part);
            if (!(v = value(s.value))) return false;
        }
        state[s.slot] = with_part(state[s.slot], at, 0, std::move(*v));
        return true;
    }

    // One operation of the step's budget for a statement (its position: `at`); false when spent.
    bool spend(NodeId at) {
        if (eval.charge(1, at)) return true;
        stop(eval.fault()->message, eval.fault()->node);
        return false;
    }

    // ------------------------------------------------ what the world asks of its host

    // Messages sent, notes written and behaviours proposed in one step, each (docs/reliability.md).
    static constexpr std::size_t max_per_step = 10'000;
    std::size_t sent_this_step = 0, noted_this_step = 0;
    // What a whole run may hold: unread messages in one mailbox, and the text of every note and
    // message its trace keeps (a 1 MiB string noted 10^4 times a step would otherwise be 10 GB).
    static constexpr std::size_t max_unread = 10'000;
    std::uint64_t run_spent = 0;   // the run's operations (Setup::max_operations) before the current step
    static constexpr std::size_t max_kept_bytes = std::size_t{64} << 20;
    std::size_t kept_bytes = 0;

    // Whether the trace may keep `text` too; else the fault that stops the run.
    bool keep(const std::string& text, NodeId node) {
        kept_bytes += text.size();
        if (kept_bytes <= max_kept_bytes) return true;
        eval.fail_at(node, fmt::format("the notes and messages of the run would pass {} MiB, the limit", max_kept_bytes >> 20));
        return false;
    }

    std::string message_text(const Value& m) const {
        if (m.kind == Kind::string) return m.text;
        if (m.kind == Kind::enumeration) return program.enums[m.ref].labels[m.member];
        const graph::RecordDesc& r = program.records[m.ref];
        for (std::size_t i = 0; i < r.fields.size(); ++i)
            if (r.fields[i] == "text") return (*m.items)[i].text;
        return {};
    }

    Value call(HostFn fn, std::vector<Value> args, NodeId node) override {
        switch (fn) {
            case HostFn::step: return Value::of_int(step);
            case HostFn::receive: {
                std::vector<Value> inbox = std::move(mailboxes[agent]);
                mailboxes[agent].clear();
                return Value::of_list(std::move(inbox));
            }
            case HostFn::send: {
                if (++sent_this_step > max_per_step)
                    return eval.fail_at(node, fmt::format("more than {} messages sent in one step", max_per_step));
                const auto to = static_cast<std::uint32_t>(args[0].integer);
                if (!world->agents[to].sink && mailboxes[to].size() >= max_unread)
                    return eval.fail_at(node, fmt::format("the mailbox of `{}` already holds {} unread messages, the limit",
                                                          world->agents[to].name, max_unread));
                std::string text = message_text(args[1]);
                if (!keep(text, node)) return Value::none();
                trace->messages.push_back({step, agent, to, std::move(text)});
                if (!world->agents[to].sink) mailboxes[to].push_back(std::move(args[1]));
                return Value::none();
            }
            case HostFn::note:
                if (++noted_this_step > max_per_step)
                    return eval.fail_at(node, fmt::format("more than {} notes written in one step", max_per_step));
                if (!keep(args[0].text, node)) return Value::none();
                trace->notes.push_back({step, agent, args[0].text});
                return Value::none();
            case HostFn::decide: return decide(std::move(args), node);
            case HostFn::last_recommended:
            case HostFn::last_desirability:
            case HostFn::last_acceptable:
            case HostFn::last_verdict: return last_decision(fn, args);
            case HostFn::executed:
            case HostFn::recommended:
            case HostFn::timeline:
            case HostFn::behaviour_id: return finished_run(fn, args, node);
        }
        return Value::none();
    }

    Value decide(std::vector<Value> blackboard, NodeId node) {
        if (proposed.empty()) {
            stop("`decide` was called with no candidate proposed", node);
            return Value::none();
        }
        // What a world puts on the blackboard is held to the policy's declared types and ranges, as
        // what a robot sends is (`decide --input`).
        for (std::size_t i = 0; i < blackboard.size() && i < program.inputs.size(); ++i)
            if (auto why = governor::outside_declared(program, program.inputs[i].type, blackboard[i], "blackboard." + program.inputs[i].name)) {
                stop("decide: " + *why, node);
                return Value::none();
            }
        DecisionRecord record;
        record.step = step;
        record.agent = agent;
        // A tie-break that draws is seeded per decision from the run's seed and the step, apart
        // from the world's generator, so that it changes none of the world's draws.
        if (program.tie_break_draw != graph::no_node)
            gov.set_tie_break_seed(seed_key ? std::optional(num::step_key(*seed_key, static_cast<std::uint64_t>(step)))
                                            : std::nullopt);
        record.decision = gov.decide(blackboard, proposed, setup->traits);
        run_spent += gov.operations();
        if (run_spent + eval.spent() > setup->max_operations) {
            stop(fmt::format("the run needs more than its budget of {} operations", setup->max_operations), node);
            return Value::none();
        }
        record.blackboard = std::move(blackboard);
        proposed.clear();
        const std::uint32_t executed = record.decision.candidates[record.decision.executed].behaviour;
        trace->decisions.push_back(std::move(record));
        if (const auto& handler = world->agents[agent].on_behaviour[executed]) exec(*handler);
        return Value::of_behaviour(executed);
    }

    // What the world sees of the run's last decision (any agent's): the recommended set in proposal
    // order, and a candidate's desirability and acceptability, that of the first candidate of its
    // behaviour; `none` (or no recommended) before the first decision or for a behaviour not proposed.
    Value last_decision(HostFn fn, const std::vector<Value>& args) const {
        if (trace->decisions.empty()) return fn == HostFn::last_recommended ? Value::of_list({}) : Value::none();
        const governor::Decision& d = trace->decisions.back().decision;
        if (fn == HostFn::last_recommended) {
            std::vector<Value> out;
            for (std::uint32_t i : d.recommended) out.push_back(Value::of_behaviour(d.candidates[i].behaviour));
            return Value::of_list(std::move(out));
        }
        for (const governor::CandidateReport& c : d.candidates) {
            if (c.behaviour != args[0].ref) continue;
            if (fn == HostFn::last_verdict) return verdict_of(c);
            return fn == HostFn::last_desirability ? Value::of_number(c.desirability) : Value::of_bool(c.desirability > 0);
        }
        return Value::none();
    }

    // A candidate's verdict as the evaluator gave it, a record of the evaluator's verdict type
    // (the one the checker gave `last_verdict`), rebuilt from its report field by field: the
    // outcome, the desirability, the branch, the others and the fields the decision reports. `none`
    // for a candidate the evaluator did not rate (a fault, or the mode `rules_only`).
    Value verdict_of(const governor::CandidateReport& c) const {
        if (c.fault || c.by_mode) return Value::none();
        const shape::EvaluatorShape& shape = program.evaluator.shape;
        const std::size_t n = program.records[shape.verdict_record].fields.size();
        std::vector<Value> fields(n);
        fields[shape.outcome_field] = Value::of_enum(shape.outcome_enum, c.outcome_index);
        fields[shape.desirability_field] = shape.desirability_number ? Value::of_number(c.desirability)
                                                                     : Value::of_int(static_cast<std::int64_t>(c.desirability));
        if (shape.branch_field) {
            const std::vector<std::string>& members = program.enums[*shape.branch_enum].members;
            const auto at = std::find(members.begin(), members.end(), c.branch);
            fields[*shape.branch_field] = Value::of_enum(*shape.branch_enum, static_cast<std::uint32_t>(at - members.begin()));
        }
        if (shape.others_field) {
            std::vector<Value> others;
            for (const std::string& o : c.others) others.push_back(Value::of_string(o));
            fields[*shape.others_field] = Value::of_list(std::move(others));
        }
        for (std::size_t i = 0; i < shape.verdict_fields.size() && i < c.verdict.size(); ++i)
            fields[shape.verdict_fields[i]] = c.verdict[i].second;
        return Value::of_items(std::make_shared<const std::vector<Value>>(std::move(fields)), Kind::record, shape.verdict_record);
    }

    // ------------------------------------------------ expectations over the finished run

    const Trace* finished = nullptr;

    Value finished_run(HostFn fn, const std::vector<Value>& args, NodeId node) {
        switch (fn) {
            case HostFn::executed: {
                const DecisionRecord* d = finished->decision_at(args[0].integer);
                return d ? Value::of_behaviour(d->decision.candidates[d->decision.executed].behaviour) : Value::none();
            }
            case HostFn::recommended: {
                std::vector<Value> out;
                if (const DecisionRecord* d = finished->decision_at(args[0].integer))
                    for (std::uint32_t i : d->decision.recommended) out.push_back(Value::of_behaviour(d->decision.candidates[i].behaviour));
                return Value::of_list(std::move(out));
            }
            case HostFn::timeline: return Value::of_string(timeline_text(*finished, program));
            default: {
                const graph::Node& n = run.graph.nodes[node];
                if (n.a == graph::no_node || n.a >= run.catalogues.size()) return Value::none();
                auto id = catalogue::match_catalogue(run.catalogues[n.a].info, timeline_of(*finished, program));
                return id ? Value::of_int(*id) : Value::none();
            }
        }
    }

    // ------------------------------------------------ a run

    void start(const Setup& s, Trace& t) {
        setup = &s;
        trace = &t;
        const scenario::ScenarioDesc& sc = run.scenarios[s.scenario];
        world = &run.worlds[sc.world];
        stopped = false;
        step = 0;
        agent = 0;
        proposed.clear();
        state.assign(world->state_slots, Value::none());
        mailboxes.assign(world->agents.size(), {});
        kept_bytes = 0;
        // A run starts clean, whatever stopped the one before (the interpreter is reused from run
        // to run), and the agents' initial values are its first work, on a budget within its own.
        eval.clear_fault();
        random.reset();
        seed_key.reset();
        if (auto key = num::seed_key(s.seed); key && !s.seed.empty()) {
            random.emplace(*key);
            seed_key = std::move(key);
        }
        eval.attach_random(random ? &*random : nullptr);
        eval.begin_budget("step", "run", s.max_operations, 0);
        for (std::size_t p = 0; p < world->params.size(); ++p) state[p] = s.params[p];
        for (std::uint32_t a = 0; a < world->agents.size(); ++a) {
            agent = a;
            const scenario::AgentProgram& ap = world->agents[a];
            for (std::size_t v = 0; v < ap.inits.size(); ++v) {
                auto init = value(ap.inits[v]);
                if (!init) return;
                state[ap.first_slot + v] = std::move(*init);
            }
        }
        run_spent = eval.spent();
    }

    void describe(const Setup& s, Trace& t) const {
        const scenario::ScenarioDesc& sc = run.scenarios[s.scenario];
        const scenario::WorldProgram& w = run.worlds[sc.world];
        t.scenario = sc.name;
        t.description = sc.doc;
        t.world = w.name;
        t.policy = sc.policy;
        t.governor = program.name;
        t.character = s.character;
        for (std::size_t i = 0; i < program.traits.size(); ++i) {
            const graph::TraitDesc& trait = program.traits[i];
            t.traits.emplace_back(trait.name, s.traits[i]);
            const auto level = static_cast<std::size_t>(s.traits[i]);
            t.levels.push_back(trait.enumeration && level < trait.levels.size() ? trait.levels[level] : std::string());
        }
        for (std::size_t i = 0; i < w.params.size(); ++i) t.params.emplace_back(w.params[i].name, s.params[i]);
        t.step_limit = s.steps;
        for (const scenario::AgentProgram& a : w.agents) t.agents.push_back({a.name, a.id, a.sink});
    }

    void finish(Trace& t) const {
        for (const scenario::AgentProgram& a : world->agents) {
            std::vector<VarState> vars;
            for (std::size_t v = 0; v < a.vars.size(); ++v) vars.push_back({a.vars[v], state[a.first_slot + v]});
            t.final_state.push_back(std::move(vars));
        }
    }
};

Interpreter::Interpreter(const scenario::RunProgram& run, governor::Workspace& governor)
    : impl_(std::make_unique<Impl>(run, governor)) {}

Interpreter::~Interpreter() = default;

Result<Setup> Interpreter::setup(std::uint32_t scenario, const std::optional<std::string>& character) const {
    const governor::Program& program = impl_->program;
    const scenario::ScenarioDesc& sc = impl_->run.scenarios[scenario];
    const std::string name = character.value_or(sc.character);
    if (name.empty()) {
        if (program.characters.empty()) return Error{fmt::format("scenario `{}` names no character and the policy has none", sc.name)};
        return Error{fmt::format("scenario `{}` names no character; choose one of the policy's with --character", sc.name)};
    }
    const governor::CharacterDesc* c = program.character(name);
    if (!c) {
        std::string names;
        for (const governor::CharacterDesc& x : program.characters) names += (names.empty() ? "" : ", ") + x.name;
        return Error{fmt::format("the policy has no character `{}`; it has {}", name, names.empty() ? "none" : names)};
    }
    return setup_for(scenario, c->traits, name);
}

Setup Interpreter::setup_for(std::uint32_t scenario, std::vector<double> traits, std::string label) const {
    const scenario::RunProgram& run = impl_->run;
    const scenario::ScenarioDesc& sc = run.scenarios[scenario];
    const scenario::WorldProgram& w = run.worlds[sc.world];
    Setup s;
    s.scenario = scenario;
    s.character = std::move(label);
    s.traits = std::move(traits);
    graph::Evaluator eval(impl_->program, run.graph);
    const std::vector<Value> no_inputs;
    const std::vector<double> no_traits;
    eval.begin_decision(no_inputs, no_traits);
    for (const scenario::ParamDesc& p : w.params) s.params.push_back(eval.eval(p.default_value));
    for (const auto& [p, node] : sc.param_sets) s.params[p] = eval.eval(node);
    for (const auto& [t, node] : sc.trait_sets) {
        const graph::Value v = eval.eval(node);
        s.traits[t] = v.kind == graph::Kind::enumeration ? static_cast<double>(v.member) : v.as_double();   // an enum trait: the member's index
    }
    s.steps = sc.steps.value_or(w.steps);
    if (sc.seed != graph::no_node) s.seed = std::to_string(eval.eval(sc.seed).integer);
    return s;
}

Trace Interpreter::run(const Setup& setup) {
    Impl& m = *impl_;
    Trace t;
    m.describe(setup, t);
    m.start(setup, t);
    for (std::int64_t step = 1; step <= setup.steps && !m.stopped; ++step) {
        m.step = step;
        t.steps_run = step;
        m.eval.begin_budget("step", "run", setup.max_operations, m.run_spent);
        m.sent_this_step = m.noted_this_step = 0;
        for (std::uint32_t a = 0; a < m.world->agents.size() && !m.stopped; ++a) {
            const scenario::AgentProgram& ap = m.world->agents[a];
            if (!ap.on_step) continue;
            m.agent = a;
            m.proposed.clear();
            m.exec(*ap.on_step);
        }
        m.run_spent += m.eval.spent();
    }
    m.finish(t);
    m.trace = nullptr;
    return t;
}

std::vector<ExpectationResult> Interpreter::expectations(const Setup& setup, const Trace& trace) {
    Impl& m = *impl_;
    const scenario::ScenarioDesc& sc = m.run.scenarios[setup.scenario];
    // The agents' variables as the run left them.
    m.state.assign(m.run.worlds[sc.world].state_slots, Value::none());
    for (std::size_t p = 0; p < setup.params.size(); ++p) m.state[p] = setup.params[p];
    const scenario::WorldProgram& w = m.run.worlds[sc.world];
    for (std::size_t a = 0; a < w.agents.size() && a < trace.final_state.size(); ++a)
        for (std::size_t v = 0; v < trace.final_state[a].size(); ++v) m.state[w.agents[a].first_slot + v] = trace.final_state[a][v].value;
    m.finished = &trace;
    std::vector<ExpectationResult> out;
    for (const scenario::ExpectDesc& x : sc.expects) {
        ExpectationResult r;
        r.text = x.text;
        r.range = x.range;
        m.eval.clear_fault();
        const Value v = m.eval.eval(x.check);
        if (const auto& f = m.eval.fault()) {
            r.detail = f->message;
        } else {
            r.passed = v.boolean;
            if (!r.passed && x.lhs != graph::no_node) {
                const Value lhs = m.eval.eval(x.lhs);
                const Value rhs = m.eval.eval(x.rhs);
                const std::string l = lhs.kind == Kind::string ? fmt::format("{:?}", lhs.text) : m.eval.to_text(lhs);
                const std::string rt = rhs.kind == Kind::string ? fmt::format("{:?}", rhs.text) : m.eval.to_text(rhs);
                r.detail = fmt::format("the left side is {}, the right side {}", l, rt);
            }
        }
        out.push_back(std::move(r));
    }
    m.eval.clear_fault();
    m.finished = nullptr;
    return out;
}

}  // namespace ethos::scenario
