#include "engine/analysis/trait_use.hpp"

#include <bit>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unordered_map>

#include "engine/builtins/registry.hpp"
#include "engine/reductions/registry.hpp"

namespace ethos::analysis {

using graph::NodeId;
using graph::Op;

namespace {

// Direction of a value in the traits it depends on. `none` for a trait-free value.
enum class Dir : std::uint8_t { none, rising, falling, mixed };

Dir flip(Dir d) { return d == Dir::rising ? Dir::falling : d == Dir::falling ? Dir::rising : d; }

// Two monotone parts added (or taken min/max of, or chosen between by a trait-free condition).
Dir join(Dir a, Dir b) {
    if (a == Dir::none) return b;
    if (b == Dir::none || a == b) return a;
    return Dir::mixed;
}

struct Use {
    std::uint64_t traits = 0;
    Dir dir = Dir::none;
};

Use combine(Use a, Use b) { return {a.traits | b.traits, join(a.dir, b.dir)}; }

// Any use of a trait-dependent operand that is not known to keep its order.
Use opaque(std::uint64_t traits) { return {traits, traits ? Dir::mixed : Dir::none}; }

class Walker {
public:
    explicit Walker(const graph::Graph& g) : g_(g) {}

    Use walk(NodeId id) {
        if (id == graph::no_node) return {};
        if (++visits_ > budget) return opaque(~std::uint64_t{0});
        const graph::Node& n = g_.nodes[id];
        switch (n.op) {
            case Op::constant: case Op::input: case Op::candidate: case Op::state: return {};
            case Op::trait: return {std::uint64_t{1} << (n.a % 64), Dir::rising};
            case Op::local: {
                auto it = locals_.find(n.slot);
                return it == locals_.end() ? Use{} : it->second;
            }
            case Op::shared: return walk_shared(n, id);
            case Op::neg: {
                Use u = walk(n.a);
                u.dir = flip(u.dir);
                return u;
            }
            case Op::add: return combine(walk(n.a), walk(n.b));
            case Op::sub: {
                Use b = walk(n.b);
                b.dir = flip(b.dir);
                return combine(walk(n.a), b);
            }
            case Op::mul:
            case Op::div: return walk_scaling(n);
            case Op::cond: {
                const Use c = walk(n.a);
                const Use u = combine(walk(n.b), walk(n.c));
                return c.traits ? opaque(c.traits | u.traits) : u;
            }
            case Op::let: return walk_let(n);
            case Op::match: {
                const Use subject = walk(n.a);
                Use u;
                for (std::uint32_t i = n.b; i < n.b + n.c; ++i) u = combine(u, walk(g_.arms[i].value));
                return subject.traits ? opaque(subject.traits | u.traits) : u;
            }
            case Op::native: return walk_native(n);
            case Op::reduce: return walk_reduce(n);
            case Op::iterate: {   // the body's rounds compose: only which traits reach it is known
                const Use init = walk(n.a);
                locals_[n.slot] = opaque(init.traits);
                const Use body = walk(n.b);
                locals_[n.slot] = opaque(init.traits | body.traits);
                return opaque(init.traits | walk(n.b).traits);
            }
            default: return walk_opaque(n);
        }
    }

private:
    static constexpr std::uint64_t budget = 1'000'000;
    const graph::Graph& g_;
    std::unordered_map<std::uint32_t, Use> locals_;
    std::unordered_map<NodeId, Use> shared_;
    std::uint64_t visits_ = 0;

    std::optional<double> constant(NodeId id) const {
        const graph::Node& n = g_.nodes[id];
        if (n.op != Op::constant || !n.constant.is_numeric()) return std::nullopt;
        return n.constant.as_double();
    }

    // A definition is walked once; its uses share the result.
    Use walk_shared(const graph::Node& n, NodeId id) {
        auto it = shared_.find(id);
        if (it != shared_.end()) return it->second;
        const Use u = walk(n.a);
        shared_.emplace(id, u);
        return u;
    }

    Use walk_scaling(const graph::Node& n) {   // mul or div
        const Use a = walk(n.a), b = walk(n.b);
        if (!a.traits && !b.traits) return {};
        // Scaling by a constant keeps (or, negative, reverses) the order; dividing a
        // constant by a trait-dependent value is left opaque.
        if (b.traits == 0 && constant(n.b)) {
            const double k = *constant(n.b);
            if (k == 0) return n.op == Op::mul ? Use{} : opaque(a.traits);
            return {a.traits, k > 0 ? a.dir : flip(a.dir)};
        }
        if (n.op == Op::mul && a.traits == 0 && constant(n.a)) {
            const double k = *constant(n.a);
            if (k == 0) return {};
            return {b.traits, k > 0 ? b.dir : flip(b.dir)};
        }
        return opaque(a.traits | b.traits);
    }

    // The body, with the bound local's use in scope (and an outer binding of its slot restored after).
    Use walk_let(const graph::Node& n) {
        const Use bound = walk(n.a);
        auto saved = locals_.find(n.slot) == locals_.end() ? std::optional<Use>{} : std::optional<Use>{locals_[n.slot]};
        locals_[n.slot] = bound;
        const Use body = walk(n.b);
        if (saved) locals_[n.slot] = *saved; else locals_.erase(n.slot);
        return body;
    }

    // A built-in call: as monotone as the built-in says it is in its arguments.
    Use walk_native(const graph::Node& n) {
        std::uint64_t all = 0;
        std::vector<Use> args;
        for (NodeId a : n.args) {
            args.push_back(walk(a));
            all |= args.back().traits;
        }
        if (!all) return {};
        switch (builtins::at(n.b).monotone) {
            case builtins::Monotone::in_first: return args[0];
            // round(x, digits, mode): increasing in x for fixed digits
            case builtins::Monotone::in_first_when_rest_trait_free: {
                for (std::size_t i = 1; i < args.size(); ++i)
                    if (args[i].traits) return opaque(all);
                return args[0];
            }
            case builtins::Monotone::in_every: {   // min, max
                Use u;
                for (const Use& a : args) u = combine(u, a);
                return u;
            }
            case builtins::Monotone::opaque: return opaque(all);
        }
        return opaque(all);
    }

    // A reduction: as monotone in its body as the reduction says it is, while the source and the
    // filter are trait-free (the body is walked with the element's local trait-free: it is one
    // element of a trait-free source).
    Use walk_reduce(const graph::Node& n) {
        const Use source = walk(n.a);
        const Use where = walk(n.args[1]);
        const Use body = walk(n.args[0]);
        const std::uint64_t all = source.traits | where.traits | body.traits;
        if (!all) return {};
        if (reductions::at(n.b).monotone == reductions::Monotone::in_body && !source.traits && !where.traits) return body;
        return opaque(all);
    }

    // Everything else (comparisons, records, lists, host calls) is
    // opaque when a trait reaches it. Only some operations keep node ids in b.
    Use walk_opaque(const graph::Node& n) {
        const bool b_is_node = n.op == Op::mod || n.op == Op::eq || n.op == Op::ne || n.op == Op::lt ||
                               n.op == Op::le || n.op == Op::gt || n.op == Op::ge || n.op == Op::and_ ||
                               n.op == Op::or_ || n.op == Op::coalesce || n.op == Op::index;
        std::uint64_t all = (n.op == Op::host ? 0 : walk(n.a).traits) | (b_is_node ? walk(n.b).traits : 0);
        for (NodeId a : n.args) all |= walk(a).traits;
        return opaque(all);
    }
};

std::string trait_names(const governor::Program& p, std::uint64_t traits) {
    std::string out;
    for (std::size_t t = 0; t < p.traits.size() && t < 64; ++t)
        if (traits >> t & 1) out += (out.empty() ? "" : ", ") + p.traits[t].name;
    return out;
}

// The node itself when it knows where it came from, else the first of its operands that does:
// an inlined call's own node has no place, its body has.
std::optional<Range> place(const graph::Graph& g, NodeId id, int depth = 0) {
    if (id == graph::no_node || id >= g.nodes.size() || depth > 64) return std::nullopt;
    const graph::Node& n = g.nodes[id];
    if (n.located) return n.range;
    if (n.op == Op::constant || n.op == Op::input || n.op == Op::trait || n.op == Op::local || n.op == Op::candidate) return std::nullopt;
    for (NodeId next : {n.op == Op::let ? n.b : n.a, n.op == Op::let ? n.a : n.b})
        if (n.op == Op::let || n.op == Op::shared || n.op == Op::neg || n.op == Op::add || n.op == Op::sub || n.op == Op::mul ||
            n.op == Op::div || n.op == Op::cond)
            if (auto r = place(g, next, depth + 1)) return r;
    for (NodeId a : n.args)
        if (auto r = place(g, a, depth + 1)) return r;
    return std::nullopt;
}

}  // namespace

TraitUse trait_use(const graph::Graph& graph, graph::NodeId node) {
    const Use u = Walker(graph).walk(node);
    return {u.traits, u.dir != Dir::mixed};
}

std::optional<ShapeError> check_tunable(const governor::Program& p) {
    auto at = [&](NodeId node, std::string message) {
        ShapeError e{std::move(message), {}, false};
        if (auto r = place(p.graph, node)) {
            e.where = *r;
            e.located = true;
        }
        return e;
    };
    if (p.traits.size() > 64) return ShapeError{"the analysis handles at most 64 traits", {}, false};
    // An enum trait's levels are no interval the analysis can cut at a breakpoint: refused at its
    // declaration until the analyses enumerate levels, never explored as if it were a number.
    for (const graph::TraitDesc& t : p.traits)
        if (t.enumeration)
            return ShapeError{fmt::format("trait `{}` is an enum trait (its levels are {}); the tuning analysis explores numeric "
                                          "traits only, and does not yet enumerate an enum trait's levels",
                                          t.name, fmt::join(t.levels, ", ")),
                              t.range, true};
    auto trait_free = [&](NodeId node, const std::string& what) -> std::optional<ShapeError> {
        if (node == graph::no_node) return std::nullopt;
        const TraitUse u = trait_use(p.graph, node);
        if (!u.traits) return std::nullopt;
        return at(node, fmt::format("{} depends on the character's traits ({}); the tuning analysis needs traits to reach a "
                                    "decision only through the thresholds",
                                    what, trait_names(p, u.traits)));
    };
    for (const governor::RuleDesc& r : p.rules)
        if (auto e = trait_free(r.when, fmt::format("rule {}", r.id))) {
            if (!e->located) e->where = r.range, e->located = true;
            return e;
        }
    for (const governor::ValueDesc& v : p.values) {
        if (auto e = trait_free(v.utility, fmt::format("the utility of `{}`", v.name))) return e;
        if (auto e = trait_free(v.persons, fmt::format("the list of `{}`", v.name))) return e;   // a per-person value's
        if (auto e = trait_free(v.who, fmt::format("the `who` of `{}`", v.name))) return e;
    }
    if (auto e = trait_free(p.risk, "the risk")) return e;
    // The mode switches the whole governor: a character-dependent one would reach the decision
    // without a threshold test, so the analyses refuse it rather than miss the switch.
    if (auto e = trait_free(p.rules_only, "the governor's mode `rules_only`")) return e;
    // So does a stated tie-break: which recommended candidate runs would turn on the character.
    if (auto e = trait_free(p.tie_break, "the governor's tie-break `tie_break`")) return e;
    // A tie-break that draws at random chooses by its seed, which the analyses do not range over:
    // refused at its first draw rather than analysed as if it chose one way.
    if (p.tie_break_draw != graph::no_node)
        return at(p.tie_break_draw, "the governor's tie-break `tie_break` draws at random; the tuning analysis needs a decision to be a "
                                    "function of the character and the blackboard, not of a seed");
    for (const governor::RecordedDesc& r : p.recorded)
        if (auto e = trait_free(r.node, fmt::format("the traced value `{}`", r.name))) return e;
    for (std::size_t i = 0; i < p.knowledge.queries.size(); ++i)
        if (auto e = trait_free(p.knowledge.queries[i], fmt::format("the knowledge-base feature `{}`", p.knowledge.schema.features[i].name)))
            return e;
    if (auto e = trait_free(p.knowledge.weight, "the knowledge base's weight")) return e;
    if (auto e = trait_free(p.knowledge.k, "the knowledge base's `k`")) return e;
    auto threshold = [&](NodeId node, const std::string& what) -> std::optional<ShapeError> {
        if (node == graph::no_node) return std::nullopt;   // a governor without risk has no risk threshold
        const TraitUse u = trait_use(p.graph, node);
        if (std::popcount(u.traits) > 1)
            return at(node, fmt::format("{} depends on several traits ({}); the tuning analysis needs each threshold to depend on one",
                                        what, trait_names(p, u.traits)));
        if (!u.monotone)
            return at(node, fmt::format("{} is not provably monotone in `{}`; the tuning analysis needs each threshold to only rise "
                                        "or only fall with its trait",
                                        what, trait_names(p, u.traits)));
        return std::nullopt;
    };
    for (const governor::ValueDesc& v : p.values) {
        if (auto e = threshold(v.positive, fmt::format("the positive threshold of `{}`", v.name))) return e;
        if (auto e = threshold(v.negative, fmt::format("the negative threshold of `{}`", v.name))) return e;
    }
    if (auto e = threshold(p.risk_threshold, "the risk threshold")) return e;
    // The assessment's trait-threshold fields, as the built-in thresholds.
    const governor::EvaluatorDesc& ev = p.evaluator;
    for (std::uint32_t i = ev.first_trait_threshold; i < ev.thresholds.size() && i < p.thresholds.size(); ++i)
        if (auto e = threshold(p.thresholds[i], fmt::format("the threshold field `{}`", ev.threshold_name(i, p.values)))) return e;
    // A comparison of two thresholds moves with two traits at once: its boundary is not a cut
    // along one trait, which is all the analysis makes.
    if (!p.threshold_pairs.empty())
        return ShapeError{"the evaluator compares two thresholds (trait against trait); the tuning analysis needs each threshold "
                          "test to compare one trait's threshold with a number (such a boundary is not axis-aligned)",
                          p.threshold_pairs.front(), true};
    return std::nullopt;
}

}  // namespace ethos::analysis
