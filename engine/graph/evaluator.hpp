// Evaluates nodes of a Graph for one decision and one candidate at a time. Shared nodes (defs)
// are cached: per decision, or per candidate when they depend on it. A fault (NaN, an index out
// of range, a failed distribution) stops the evaluation and is kept with the node it came from.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/graph/format.hpp"
#include "engine/graph/graph.hpp"
#include "engine/graph/list_pool.hpp"

namespace ethos::num {
class PythonRandom;
}

namespace ethos::graph {

struct Fault {
    NodeId node = no_node;
    std::string message;
    std::optional<std::uint32_t> threshold;   // the threshold compared had faulted when it was computed
};

// A comparison of a number with one of the governor's thresholds, as an evaluator made it: what
// the character can change in a decision, and all it can (the checker lets a threshold do nothing
// else). The analysis re-evaluates the threshold at other characters and applies the same test.
struct ThresholdTest {
    std::uint32_t threshold = 0;   // index into Program::thresholds
    Op op = Op::lt;                // as written: `quantity op threshold`, or `threshold op quantity`
    bool threshold_left = false;
    double quantity = 0;
    double value = 0;              // the threshold's
    bool result = false;
    // A comparison of two thresholds (trait against trait): `threshold op other`, threshold_left,
    // with `quantity` the other's value. Not axis-aligned: the analyses refuse an evaluator that
    // can make one (governor::Program::threshold_pairs).
    std::optional<std::uint32_t> other;

    bool holds_at(double threshold_value) const;
};

// Told of every branch an evaluation takes, for a coverage report (`ethos test --coverage`): an
// `if` (a `cond` node: arm 0 its then, 1 its else) or a `match` (the arm's index). Optional: an
// evaluator without one pays a test of a null pointer per branch.
class BranchSink {
public:
    virtual void branch(NodeId node, std::uint32_t arm) = 0;

protected:
    ~BranchSink() = default;
};

// The scenario interpreter behind `Op::host` nodes.
class Host {
public:
    virtual Value call(HostFn fn, std::vector<Value> args, NodeId node) = 0;

protected:
    ~Host() = default;
};

class Evaluator {
public:
    explicit Evaluator(const Program& program);
    // Evaluates another graph (a world's) with the program's types, behaviours and enums.
    Evaluator(const Program& program, const Graph& graph);

    // For a world's graph: the state that `Op::state` reads and the host that runs `Op::host`.
    void attach_world(const std::vector<Value>* state, Host* host) {
        state_ = state;
        host_ = host;
    }
    // The generator a built-in that draws uses (builtins::Call::random); none: such a call faults.
    // The run that owns it attaches it; it must outlive its use.
    void attach_random(num::PythonRandom* random) { random_ = random; }
    // Where the branches taken are told (none: nowhere); the sink must outlive its use.
    void set_branch_sink(BranchSink* sink) { branches_ = sink; }

    // A fault raised by the host for the node it was called from.
    Value fail_at(NodeId id, std::string message) { return fail(id, std::move(message)); }

    // Starts a decision: the blackboard (aligned with program.inputs) and the character's traits.
    void begin_decision(const std::vector<Value>& inputs, const std::vector<double>& traits);
    // Starts rating one candidate: per-candidate caches are cleared, decision caches kept.
    void begin_candidate(std::uint32_t behaviour);
    // Starts explaining one candidate after the decision: as begin_candidate, on a budget of its own.
    void begin_explanation(std::uint32_t behaviour);

    Value eval(NodeId id);
    void set_local(std::uint32_t slot, Value v);
    // An empty element vector for a list or record the caller builds (Value::of_items), from this
    // evaluator's pool (list_pool.hpp): steady-state evaluation allocates none.
    ListPool::Items new_items() { return lists_.take(); }

    // Definitions used by definitions make tall graphs, and evaluation recurses along them: deeper
    // than this, or more stack than this (frames are several times larger under the sanitizers),
    // is a fault, well before the end of a thread's stack.
    static constexpr std::uint32_t max_depth = 2000;
    static constexpr std::uintptr_t max_stack_bytes = 3u << 20;

    // What rating one candidate (or what a decision computes before them), or one step of a
    // scenario, may cost (docs/reliability.md): evaluating a node is one operation, and building a
    // string one per 16 bytes of it. Beyond the budget, or a string beyond its limit, is a fault.
    // Every candidate's rating draws on one budget for the whole decision too, so that many
    // candidates that each stay within theirs still end: once it is spent, the candidates left
    // fault at once and are decided by their rules.
    static constexpr std::uint64_t max_operations = 10'000'000;
    static constexpr std::uint64_t max_decision_operations = 100'000'000;
    static constexpr std::size_t max_string_bytes = 1u << 20;
    static constexpr std::size_t string_bytes_per_operation = 16;
    // A new budget of max_operations, for `what` ("step"), drawn from an outer one ("run") of
    // `outer_limit` operations of which `outer_spent` are gone; begin_decision and begin_candidate
    // start their own.
    void begin_budget(const char* what, const char* outer = nullptr, std::uint64_t outer_limit = 0, std::uint64_t outer_spent = 0) {
        spent_ = 0;
        budget_of_ = what;
        outer_of_ = outer;
        outer_limit_ = outer_limit;
        limit_ = outer ? std::min(max_operations, outer_limit - std::min(outer_spent, outer_limit)) : max_operations;
    }
    // The operations spent in the current budget.
    std::uint64_t spent() const { return spent_; }
    // …and in the current decision, its candidates' ratings included.
    std::uint64_t decision_spent() const { return decision_spent_ + spent_; }
    // Spends `n` operations on work outside the graph (a statement of a world); false, with a
    // fault at `id`, when the budget is gone.
    bool charge(std::uint64_t n, NodeId id);

    const std::optional<Fault>& fault() const { return fault_; }
    // The threshold tests made since the candidate began, in order.
    const std::vector<ThresholdTest>& threshold_tests() const { return tests_; }
    void clear_fault() { fault_.reset(); }

    // How the language shows a value in a string ("1.0", an enum label, "['safety']"): format.hpp.
    std::string to_text(const Value& v) const { return language_text(v, p_); }
    std::string pylist(const Value& list) const { return python_list(list, p_); }

private:
    const Program& p_;
    const Graph& g_;
    const std::vector<Value>* inputs_ = nullptr;
    const std::vector<double>* traits_ = nullptr;
    const std::vector<Value>* state_ = nullptr;
    Host* host_ = nullptr;
    num::PythonRandom* random_ = nullptr;
    BranchSink* branches_ = nullptr;
    std::uint32_t candidate_ = 0;
    std::vector<Value> locals_;
    std::vector<Value> arguments_;   // of the built-in calls in progress, innermost last
    ListPool lists_;
    std::vector<Value> cache_;
    std::vector<std::uint32_t> cache_epoch_;
    std::uint32_t decision_epoch_ = 1, candidate_epoch_ = 1;
    std::optional<Fault> fault_;
    std::vector<ThresholdTest> tests_;
    std::uint32_t depth_ = 0;   // of eval() calls in progress
    std::uintptr_t stack_base_ = 0;   // the frame of the outermost eval() in progress
    std::uint64_t spent_ = 0;         // operations of the current budget
    std::uint64_t limit_ = max_operations;   // …and what it may spend: less when an outer budget is nearly gone
    const char* budget_of_ = "decision";
    const char* outer_of_ = nullptr;
    std::uint64_t outer_limit_ = 0;
    std::uint64_t decision_spent_ = 0;   // by the budgets of this decision before the current one
    // The discretised distributions kept by the built-in discretise (builtins::BinsCache).
    std::map<std::array<double, 9>, std::shared_ptr<const num::Bins>> bins_cache_;

    // The results of pure kernels (kernel.hpp) by kernel and distribution; each entry keeps its
    // distribution alive, so that an address is never reused for another while it is a key.
    struct KernelMemo {
        using Key = std::pair<std::uint32_t, const num::Bins*>;
        struct Entry {
            std::shared_ptr<const num::Bins> bins;
            KernelResult result;
        };
        static constexpr std::size_t limit = 4096;
        std::map<Key, Entry> results;
    } kernel_memo_;

    class NativeCall;   // a built-in's view of this evaluator (builtins::Call)

    Value fail(NodeId id, std::string message);
    // The common operations are evaluated in eval_node itself; the rarer or bulkier ones in
    // functions of their own that are never inlined into it, as eval_node's frame is paid for at
    // every level of a nested evaluation (max_depth, max_stack_bytes).
    Value eval_node(NodeId id);
    // The value of `id` where it is already kept (a constant, an input, a local, the world's state,
    // a def computed in this decision or candidate), charged as eval() charges it; null when it
    // must be evaluated (or eval() would fault). Read it at once: a later evaluation may rebind a local.
    const Value* peek(NodeId id);
    [[gnu::noinline]] Value too_deep(NodeId id);
    [[gnu::noinline]] Value over_budget(NodeId id);
    // Whether a string of `bytes` may be made: within max_string_bytes, and paid for (else a fault).
    bool string_fits(std::size_t bytes, NodeId id);
    bool eval_args(const Node& n, std::vector<Value>& out);   // false on a fault
    Value arith(const Node& n, NodeId id);
    Value compare(const Node& n, NodeId id);
    Value test_threshold(const Node& n, NodeId id, const Value& a, const Value& b);
    [[gnu::noinline]] Value negate(const Node& n, NodeId id);
    [[gnu::noinline]] Value bin_field(const Node& n);
    [[gnu::noinline]] Value index(const Node& n, NodeId id);
    [[gnu::noinline]] Value aggregate(const Node& n);   // a list or a record
    [[gnu::noinline]] Value host(const Node& n, NodeId id);
    [[gnu::noinline]] Value native(const Node& n, NodeId id);
    [[gnu::noinline]] Value reduce(const Node& n, NodeId id);
    [[gnu::noinline]] Value iterate(const Node& n, NodeId id);
    // The reduction by its kernel, or nothing when the walk must do it (kernel.hpp).
    std::optional<Value> reduce_by_kernel(const Node& n, const Value& source);
    [[gnu::noinline]] Value match(const Node& n, NodeId id);
};

}  // namespace ethos::graph
