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
std::vector<double> outcome_key(const governor::Decision& d) {
    std::vector<double> key{static_cast<double>(d.candidates[d.executed].behaviour)};
    for (const governor::CandidateReport& c : d.candidates) key.push_back(c.desirability);
    return key;
}

// One comparison to cut along: `quantity` against the threshold `node` of one trait.
struct Comparison {
    Constraint c;
    NodeId node = graph::no_node;
    graph::ThresholdTest test;
    std::size_t at = 0;   // the candidate's index in the decision
};

}  // namespace

struct Explorer::Impl {
    const scenario::RunProgram& run;
    governor::Workspace& gov;
    scenario::Interpreter& interp;
    const governor::Program& program;
    graph::Evaluator probe;                       // evaluates thresholds at chosen trait values
    std::optional<ShapeError> shape;
    std::unordered_map<NodeId, std::optional<std::uint32_t>> threshold_trait;   // the one trait a threshold reads
    std::vector<Constraint> constraints;

    Impl(const scenario::RunProgram& r, governor::Workspace& g, scenario::Interpreter& i)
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

    // The threshold tests the candidates of a decision made, at the character it was rated at.
    // Which tests an evaluator makes depends only on the outcomes of the tests before them, so a
    // cell where every test it makes has one outcome decides alike everywhere (explore refines
    // the cells until that holds).
    std::vector<Comparison> comparisons(std::uint32_t scenario, std::int64_t step, const governor::Decision& decision) {
        std::vector<Comparison> out;
        for (std::size_t at = 0; at < decision.candidates.size(); ++at) {
            const governor::CandidateReport& r = decision.candidates[at];
            Constraint base;
            base.scenario = scenario;
            base.step = step;
            base.candidate = r.behaviour;
            if (program.evaluator.shape.branch_field) {   // else the outcome stands for the branch, and says nothing of the test
                base.branch = r.branch;
                base.branch_label = r.branch_label;
            }
            for (const graph::ThresholdTest& test : r.tests) {
                const governor::ThresholdDesc& t = program.evaluator.thresholds[test.threshold];
                Comparison cmp{base, program.thresholds[test.threshold], test, at};
                cmp.c.kind = t.kind == governor::ThresholdDesc::Kind::risk       ? Constraint::Kind::risk
                             : t.kind == governor::ThresholdDesc::Kind::assessed ? Constraint::Kind::assessed
                                                                                  : Constraint::Kind::value;
                cmp.c.value = t.value;
                cmp.c.positive = t.kind == governor::ThresholdDesc::Kind::positive;
                cmp.c.quantity = test.quantity;
                out.push_back(cmp);
            }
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
        return cmp.test.holds_at(t.as_double());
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

    static bool same_test(const Comparison& a, const Comparison& b) {
        return a.c.candidate == b.c.candidate && a.test.threshold == b.test.threshold && a.test.op == b.test.op &&
               a.test.threshold_left == b.test.threshold_left && a.test.quantity == b.test.quantity;
    }

    // The cells of `box` at decision `d`, each with the outcome of its character. The box is cut
    // along the tests the decision made; when a cell's character makes a test that was not cut
    // along (an evaluator tests the risk only once the values pass, say), the whole box is cut
    // again with it, until every test made anywhere in the box is a cut: then each cell decides
    // alike throughout.
    Result<std::vector<std::pair<Box, std::vector<double>>>> rate_cells(std::uint32_t scenario, const Box& box, const scenario::DecisionRecord& d,
                                                                      std::vector<Comparison> cmps, Exploration& ex,
                                                                      const CellObserver& observe, std::size_t max_cells) {
        std::vector<std::uint32_t> candidates;
        for (const governor::CandidateReport& c : d.decision.candidates) candidates.push_back(c.behaviour);
        for (;;) {
            const std::size_t reasons = constraints.size();
            auto split = cells(box, cmps, d);
            if (!split) return split.error();
            std::vector<std::pair<Box, std::vector<double>>> out;
            std::vector<governor::Decision> seen;   // for `observe`, once the cells are final
            bool grew = false;
            for (Box& cell : split.value()) {
                if (ex.cells + out.size() + 1 > max_cells)
                    return Error{fmt::format("the analysis of scenario `{}` needs more than {} cells of character space; fix some "
                                             "traits (--fix) to analyse a slice of it",
                                             run.scenarios[scenario].name, max_cells)};
                // Only the outcome matters here: explanations are not rendered.
                const governor::Decision& decision =
                    gov.decide(d.blackboard, candidates, simple_point(cell, program.traits), governor::Explain::on_request);
                for (const Comparison& made : comparisons(scenario, d.step, decision))
                    if (std::none_of(cmps.begin(), cmps.end(), [&](const Comparison& c) { return same_test(c, made); })) {
                        cmps.push_back(made);
                        grew = true;
                    }
                if (grew) break;
                if (observe) seen.push_back(decision);
                out.emplace_back(std::move(cell), outcome_key(decision));
            }
            if (grew) {
                constraints.resize(reasons);   // cut again: the reasons are found again
                continue;
            }
            ex.cells += out.size();
            for (const governor::Decision& decision : seen) observe(scenario, d, decision);
            return out;
        }
    }

    std::int32_t first_difference(std::uint32_t scenario, const std::vector<double>& inside, const std::vector<double>& outside) {
        std::uint32_t trait = 0;
        while (trait + 1 < inside.size() && inside[trait] == outside[trait]) ++trait;
        const scenario::Trace a = interp.run(interp.setup_for(scenario, inside, "custom"));
        const scenario::Trace b = interp.run(interp.setup_for(scenario, outside, "custom"));
        auto reason = [&](const Comparison& x, const Comparison& y) {
            Constraint c = x.c;
            c.trait = trait;
            const bool inside_low = inside[trait] < outside[trait];
            c.breakpoint = inside_low ? inside[trait] : outside[trait];
            c.passes_low = inside_low ? x.test.result : y.test.result;
            constraints.push_back(c);
            return static_cast<std::int32_t>(constraints.size() - 1);
        };
        // Up to the first verdict that differs the runs are one run: the same steps, blackboards
        // and candidates, each candidate making its tests in the same order until one differs.
        // A test that differs for a candidate whose verdict does not (the value already failed
        // another check) decides nothing; the first that differs where the verdict does decides.
        for (std::size_t i = 0; i < a.decisions.size() && i < b.decisions.size(); ++i) {
            const governor::Decision& da = a.decisions[i].decision;
            const governor::Decision& db = b.decisions[i].decision;
            if (a.decisions[i].step != b.decisions[i].step || da.candidates.size() != db.candidates.size()) break;
            const std::vector<Comparison> ca = comparisons(scenario, a.decisions[i].step, da);
            const std::vector<Comparison> cb = comparisons(scenario, b.decisions[i].step, db);
            for (std::size_t k = 0; k < ca.size() && k < cb.size(); ++k) {
                if (same_test(ca[k], cb[k]) && ca[k].test.result == cb[k].test.result) continue;
                if (da.candidates[ca[k].at].desirability != db.candidates[ca[k].at].desirability) return reason(ca[k], cb[k]);
            }
            if (ca.size() != cb.size() || outcome_key(da) != outcome_key(db)) break;
        }
        return no_difference;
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
                const std::vector<double> here = outcome_key(d.decision);
                const std::vector<Comparison> cmps = comparisons(scenario, d.step, d.decision);
                std::vector<Box> same;
                std::map<std::vector<double>, std::vector<Box>> elsewhere;
                for (const Box& box : region) {
                    auto rated = rate_cells(scenario, box, d, cmps, ex, observe, max_cells);
                    if (!rated) return rated.error();
                    for (auto& [cell, key] : rated.value()) (key == here ? same : elsewhere[key]).push_back(std::move(cell));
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

Explorer::Explorer(const scenario::RunProgram& run, governor::Workspace& governor, scenario::Interpreter& interpreter)
    : impl_(std::make_unique<Impl>(run, governor, interpreter)) {}

Explorer::~Explorer() = default;

std::optional<ShapeError> Explorer::shape_error() const { return impl_->shape; }

Result<Exploration> Explorer::explore(std::uint32_t scenario, const Box& space, const CellObserver& observe, std::size_t max_cells) {
    return impl_->explore(scenario, space, observe, max_cells);
}

std::int32_t Explorer::first_difference(std::uint32_t scenario, const std::vector<double>& inside, const std::vector<double>& outside) {
    return impl_->first_difference(scenario, inside, outside);
}

const std::vector<Constraint>& Explorer::constraints() const { return impl_->constraints; }

}  // namespace ethos::analysis
