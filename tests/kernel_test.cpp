// Kernels (engine/graph/kernel.hpp) are a fast path of the tree walk and nothing else: every
// traced definition of tests/governor/kernels.policy, evaluated with the kernels and with the
// walk alone, gives the same value to the bit, the same operation count and the same fault; the
// reductions that can be kernels are, and those that cannot are left to the walk.
#include <doctest/doctest.h>

#include <bit>
#include <string>
#include <vector>

#include "engine/graph/evaluator.hpp"
#include "support/loaded_governor.hpp"

namespace ethos::test {
namespace {

using graph::Kind;
using graph::Op;
using graph::Value;

// The program with every kernel taken away: what the walk alone computes.
governor::Program walk_only(const governor::Program& p) {
    governor::Program out = p;
    out.graph.kernels.clear();
    for (graph::Node& n : out.graph.nodes)
        if (n.op == Op::reduce) n.c = graph::no_node;
    return out;
}

// The reduction a traced definition is (through a field of its result), if any.
const graph::Node* reduction_of(const governor::Program& p, graph::NodeId id) {
    const graph::Node* n = &p.graph.nodes[id];
    while (n->op == Op::shared || n->op == Op::bin_field || n->op == Op::field || n->op == Op::native)
        n = &p.graph.nodes[n->op == Op::native ? n->args[0] : n->a];
    return n->op == Op::reduce ? n : nullptr;
}

std::string shown(const graph::Evaluator& ev, const Value& v) {
    if (ev.fault()) return "fault: " + ev.fault()->message;
    if (v.kind == Kind::number) return "number " + std::to_string(std::bit_cast<std::uint64_t>(v.number));
    if (v.kind == Kind::bin) return "bin " + std::to_string(v.ref);
    return "kind " + std::to_string(static_cast<int>(v.kind)) + " " + ev.to_text(v);
}

}  // namespace

TEST_CASE("kernels: each reduction over a distribution gives the walk's value, operation count and fault") {
    const auto g = load_governor(ETHOS_SOURCE_DIR "/tests/governor/kernels.policy");
    REQUIRE_MESSAGE(g->governor, g->problems);
    const governor::Program& fast = g->governor->program();
    const governor::Program slow = walk_only(fast);
    REQUIRE(fast.recorded.size() == 18);
    for (const governor::RecordedDesc& rec : fast.recorded) {
        const graph::Node* r = reduction_of(fast, rec.node);
        REQUIRE_MESSAGE(r, rec.name);
        CHECK_MESSAGE((r->c != graph::no_node) == (rec.name.rfind("k_", 0) == 0), rec.name);   // k_…: a kernel; walk_…: not
    }
    const std::uint32_t fetch = *fast.behaviour("fetch");
    graph::Evaluator with(fast), without(slow);
    for (const double spread : {0.0, 1.5, 4.0}) {
        for (const double cut : {-1.0, 0.0, 0.35}) {
            const std::vector<Value> inputs{Value::of_int(1), Value::of_number(spread)};
            const std::vector<double> traits{2.0, cut, 2.0};
            // Twice: the second time the pure kernels' results come from their memo.
            for (int pass = 0; pass < 2; ++pass) {
                with.begin_decision(inputs, traits);
                without.begin_decision(inputs, traits);
                with.begin_candidate(fetch);
                without.begin_candidate(fetch);
                for (const governor::RecordedDesc& rec : fast.recorded) {
                    const std::uint64_t before_with = with.spent(), before_without = without.spent();
                    const Value a = with.eval(rec.node);
                    const Value b = without.eval(rec.node);
                    const std::string context = rec.name + " at spread " + std::to_string(spread) + ", cut " + std::to_string(cut);
                    CHECK_MESSAGE(shown(with, a) == shown(without, b), context);
                    CHECK_MESSAGE(with.spent() - before_with == without.spent() - before_without, context);
                    if (with.fault() && without.fault()) CHECK_MESSAGE(with.fault()->node == without.fault()->node, context);
                    with.clear_fault();
                    without.clear_fault();
                }
            }
        }
    }
}

TEST_CASE("kernels: a fault inside a reduction is the walk's, at the walk's place") {
    const auto g = load_governor(ETHOS_SOURCE_DIR "/tests/governor/kernels.policy");
    REQUIRE_MESSAGE(g->governor, g->problems);
    const governor::Program& p = g->governor->program();
    graph::Evaluator ev(p);
    const std::vector<Value> inputs{Value::of_int(1), Value::of_number(1.0)};   // kept: the evaluator reads them
    const std::vector<double> traits{2.0, 0.0, 2.0};
    ev.begin_decision(inputs, traits);
    ev.begin_candidate(0);
    for (const governor::RecordedDesc& rec : p.recorded) {
        (void)ev.eval(rec.node);
        if (rec.name == "k_fault") {
            REQUIRE(ev.fault());
            CHECK(ev.fault()->message == "division by zero");
        } else if (rec.name == "k_empty") {
            REQUIRE(ev.fault());
            CHECK(ev.fault()->message == "the reduction has no element");
        } else {
            CHECK_MESSAGE(!ev.fault(), rec.name);
        }
        ev.clear_fault();
    }
}

TEST_CASE("kernels: the facility's reductions over its wellbeing distribution are kernels, and those over lists are not") {
    const auto g = load_governor(ETHOS_SOURCE_DIR "/policies/facility.policy");
    REQUIRE_MESSAGE(g->governor, g->problems);
    const graph::Graph& graph = g->governor->program().graph;
    const SourceSet* sources = g->governor->governor().sources();
    REQUIRE(sources);
    std::size_t over_bins = 0, kernels = 0;
    for (const graph::Node& n : graph.nodes) {
        if (n.op != Op::reduce) continue;
        // medication/utilities.policy's three reduce the distribution; std.psrb's, lists.
        const std::string path{sources->file(n.range.file).path()};
        const bool bins = path.size() >= 16 && path.compare(path.size() - 16, 16, "utilities.policy") == 0;
        over_bins += bins;
        kernels += n.c != graph::no_node;
        CHECK_MESSAGE((n.c != graph::no_node) == bins, sources->position(n.range));
    }
    CHECK(over_bins == 3);
    CHECK(graph.kernels.size() == kernels);
}

}  // namespace ethos::test
