#include "engine/analysis/explorer.hpp"

#include <algorithm>
#include <deque>
#include <fmt/format.h>
#include <map>
#include <unordered_map>

#include "engine/graph/evaluator.hpp"
#include "engine/scenario/timeline.hpp"

namespace ethos::analysis {

using graph::NodeId;
using graph::Value;

namespace {

// What a decision does, as far as the world and the timeline can tell: the executed behaviour,
// then each candidate's desirability.
std::vector<int> outcome_key(const governor::Decision& d) {
    std::vector<int> key{static_cast<int>(d.candidates[d.executed].behaviour)};
    for (const governor::CandidateReport& c : d.candidates) key.push_back(c.desirability);
    return key;
}

// One comparison to cut along: `quantity` against the threshold `node` of one trait.
struct Comparison {
    Constraint c;
    NodeId node = graph::no_node;
};

}  // namespace

struct Explorer::Impl {
    const graph::RunProgram& run;
    governor::Workspace& gov;
    scenario::Interpreter& interp;
    const graph::GovernorProgram& program;
    graph::Evaluator probe;                       // evaluates thresholds at chosen trait values
    std::optional<ShapeError> shape;
    std::unordered_map<NodeId, std::optional<std::uint32_t>> threshold_trait;   // the one trait a threshold reads
    std::vector<Constraint> constraints;

    Impl(const graph::RunProgram& r, governor::Workspace& g, scenario::Interpreter& i)
        : run(r), gov(g), interp(i), program(g.program()), probe(g.program()), shape(check_tunable(g.program())) {}

    std::optional<std::uint32_t> trait_of(NodeId node) {
        auto it = threshold_trait.find(node);
        if (it != threshold_trait.end()) return it->second;
        const TraitUse u = trait_use(program.graph, node);
        std::optional<std::uint32_t> t;
        if (u.traits) t = static_cast<std::uint32_t>(std::countr_zero(u.traits));
        threshold_trait.emplace(node, t);
        return t;
    }

    // The comparisons the candidates of decision `d` make, as the report at one character shows
    // them; which comparisons are made does not depend on the character, only their outcomes.
    std::vector<Comparison> comparisons(std::uint32_t scenario, const scenario::DecisionRecord& d) {
        std::vector<Comparison> out;
        for (const governor::CandidateReport& r : d.decision.candidates) {
            if (r.branch != governor::Branch::bend && r.branch != governor::Branch::restrict) continue;
            Constraint base;
            base.scenario = scenario;
            base.step = d.step;
            base.candidate = r.behaviour;
            base.bend = r.branch == governor::Branch::bend;
            for (const governor::ValueCheck& check : r.checks) {
                std::uint32_t vi = 0;
                while (vi < program.values.size() && program.values[vi].name != check.value) ++vi;
                if (vi == program.values.size()) continue;
                Comparison cmp{base, check.positive ? program.values[vi].positive : program.values[vi].negative};
                cmp.c.kind = Constraint::Kind::value;
                cmp.c.value = vi;
                cmp.c.positive = check.positive;
                cmp.c.quantity = check.utility;
                out.push_back(cmp);
            }
            Comparison risk{base, program.risk_threshold};
            risk.c.kind = Constraint::Kind::risk;
            risk.c.quantity = r.risk;
            out.push_back(risk);
        }
        return out;
    }

    // Whether the comparison passes when its trait is `x` (the other traits as in `at`).
    Result<bool> passes(const Comparison& cmp, const scenario::DecisionRecord& d, std::vector<double> at, double x) {
        at[cmp.c.trait] = x;
        probe.begin_decision(d.blackboard, at);
        probe.begin_candidate(cmp.c.candidate);
        const Value t = probe.eval(cmp.node);
        if (const auto& f = probe.fault()) {
            const std::string message = fmt::format("a threshold failed at {} = {}: {}", program.traits[cmp.c.trait].name,
                                                    graph::python_repr(x), f->message);
            probe.clear_fault();
            return Error{message};
        }
        const double threshold = t.as_double();
        return cmp.c.kind == Constraint::Kind::value ? !(cmp.c.quantity < threshold) : !(cmp.c.quantity > threshold);
    }

    // Cuts `box` along every breakpoint of `cmps` inside it.
    Result<std::vector<Box>> cells(const Box& box, const std::vector<Comparison>& cmps, const scenario::DecisionRecord& d) {
        const std::vector<double> at = simple_point(box, program.traits);
        std::vector<std::vector<std::pair<double, std::int32_t>>> cuts(program.traits.size());
        for (Comparison cmp : cmps) {
            const auto trait = trait_of(cmp.node);
            if (!trait) continue;
            cmp.c.trait = *trait;
            const Interval& span = box.traits[*trait];
            if (span.lo.value == span.hi.value) continue;
            auto lo = passes(cmp, d, at, span.lo.value);
            auto hi = passes(cmp, d, at, span.hi.value);
            if (!lo) return lo.error();
            if (!hi) return hi.error();
            if (lo.value() == hi.value()) continue;
            std::optional<Error> failed;
            const bool integer = program.traits[*trait].integer;
            cmp.c.breakpoint = breakpoint(span.lo.value, span.hi.value, integer, [&](double x) {
                auto p = passes(cmp, d, at, x);
                if (!p) {
                    if (!failed) failed = p.error();
                    return lo.value();
                }
                return p.value();
            });
            if (failed) return *failed;
            cmp.c.passes_low = lo.value();
            constraints.push_back(cmp.c);
            cuts[*trait].emplace_back(cmp.c.breakpoint, static_cast<std::int32_t>(constraints.size() - 1));
        }
        std::vector<Box> out{box};
        for (std::size_t t = 0; t < cuts.size(); ++t) {
            auto& cs = cuts[t];
            if (cs.empty()) continue;
            std::stable_sort(cs.begin(), cs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            cs.erase(std::unique(cs.begin(), cs.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), cs.end());
            std::vector<Box> split;
            for (const Box& b : out) {
                Bound lo = b.traits[t].lo;
                for (const auto& [value, why] : cs) {
                    Box piece = b;
                    piece.traits[t] = {lo, {value, why}};
                    split.push_back(std::move(piece));
                    lo = {next_up(value, program.traits[t].integer), why};
                }
                Box last = b;
                last.traits[t] = {lo, b.traits[t].hi};
                split.push_back(std::move(last));
            }
            out = std::move(split);
        }
        return out;
    }

    Result<Exploration> explore(std::uint32_t scenario, const Box& requested, const CellObserver& observe, std::size_t max_cells) {
        if (shape) return Error{shape->message};
        Exploration ex;
        ex.scenario = scenario;
        ex.space = requested;
        // A scenario's own trait settings pin those traits.
        const scenario::Setup pinned = interp.setup_for(scenario, simple_point(requested, program.traits), "custom");
        for (const auto& [t, node] : run.scenarios[scenario].trait_sets) {
            (void)node;
            ex.space.traits[t] = {{pinned.traits[t], no_reason}, {pinned.traits[t], no_reason}};
        }
        struct Pending {
            std::vector<Box> region;
            std::size_t from = 0;
        };
        std::deque<Pending> queue{{{ex.space}, 0}};
        while (!queue.empty()) {
            Pending p = std::move(queue.front());
            queue.pop_front();
            const std::vector<double> at = simple_point(p.region.front(), program.traits);
            scenario::Trace trace = interp.run(interp.setup_for(scenario, at, "custom"));
            ++ex.runs;
            std::vector<Box> region = std::move(p.region);
            for (std::size_t i = p.from; i < trace.decisions.size(); ++i) {
                const scenario::DecisionRecord& d = trace.decisions[i];
                const std::vector<int> here = outcome_key(d.decision);
                const std::vector<Comparison> cmps = comparisons(scenario, d);
                std::vector<std::uint32_t> candidates;
                for (const governor::CandidateReport& c : d.decision.candidates) candidates.push_back(c.behaviour);
                std::vector<Box> same;
                std::map<std::vector<int>, std::vector<Box>> elsewhere;
                for (const Box& box : region) {
                    auto split = cells(box, cmps, d);
                    if (!split) return split.error();
                    for (Box& cell : split.value()) {
                        if (++ex.cells > max_cells)
                            return Error{fmt::format("the analysis of scenario `{}` needs more than {} cells of character space; fix some "
                                                     "traits (--fix) to analyse a slice of it",
                                                     run.scenarios[scenario].name, max_cells)};
                        // Only the outcome matters here: explanations are not rendered.
                        const governor::Decision& decision =
                            gov.decide(d.blackboard, candidates, simple_point(cell, program.traits), governor::Explain::on_request);
                        if (observe) observe(scenario, d, decision);
                        const std::vector<int> key = outcome_key(decision);
                        (key == here ? same : elsewhere[key]).push_back(std::move(cell));
                    }
                }
                if (same.empty())
                    return Error{fmt::format("the analysis of scenario `{}` lost its run at step {}: the decision taken there "
                                             "differs from the decision of the same character rated again",
                                             run.scenarios[scenario].name, d.step)};
                simplify(same, program.traits);
                region = std::move(same);
                for (auto& [key, boxes] : elsewhere) {
                    simplify(boxes, program.traits);
                    queue.push_back({std::move(boxes), i + 1});
                }
            }
            Leaf leaf;
            leaf.region = std::move(region);
            leaf.timeline = scenario::timeline_of(trace, program);
            leaf.trace = std::move(trace);
            ex.leaves.push_back(std::move(leaf));
        }
        return ex;
    }
};

Explorer::Explorer(const graph::RunProgram& run, governor::Workspace& governor, scenario::Interpreter& interpreter)
    : impl_(std::make_unique<Impl>(run, governor, interpreter)) {}

Explorer::~Explorer() = default;

std::optional<ShapeError> Explorer::shape_error() const { return impl_->shape; }

Result<Exploration> Explorer::explore(std::uint32_t scenario, const Box& space, const CellObserver& observe, std::size_t max_cells) {
    return impl_->explore(scenario, space, observe, max_cells);
}

const std::vector<Constraint>& Explorer::constraints() const { return impl_->constraints; }

}  // namespace ethos::analysis
