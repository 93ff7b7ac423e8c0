#include "engine/graph/evaluator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "engine/builtins/call.hpp"
#include "engine/builtins/registry.hpp"
#include "engine/graph/kernel.hpp"
#include "engine/reductions/registry.hpp"

namespace ethos::graph {

namespace {

std::partial_ordering int_and_double(std::int64_t i, double d) {
    if (std::isnan(d)) return std::partial_ordering::unordered;
    if (d >= 9223372036854775808.0) return std::partial_ordering::less;
    if (d < -9223372036854775808.0) return std::partial_ordering::greater;
    const double whole = std::floor(d);
    const auto w = static_cast<std::int64_t>(whole);   // exact: |whole| < 2^63
    if (i != w) return i <=> w;
    return whole < d ? std::partial_ordering::less : std::partial_ordering::equivalent;
}

}  // namespace

std::partial_ordering compare_numbers(const Value& a, const Value& b) {
    const bool ai = a.kind == Kind::integer, bi = b.kind == Kind::integer;
    if (ai && bi) return a.integer <=> b.integer;
    if (ai) return int_and_double(a.integer, b.number);
    if (bi) return 0 <=> int_and_double(b.integer, a.number);
    return a.number <=> b.number;
}

// The items only this value holds are taken apart one level at a time: a node's nested items are
// moved out of it before it is destroyed, so destroying it destroys only flat values. The nodes
// still to take apart are chained through the first element of each (whose items were moved out
// to make room), so nothing is allocated; a node another value shares is only let go. The
// elements are not const objects (only the vector is), so writing them through const_cast is
// sound, and only ever done to a node this value alone owns.
void Value::release_items() noexcept {
    using Items = std::shared_ptr<const std::vector<Value>>;
    Items node = std::move(items), pending;
    while (node || pending) {
        if (!node) {   // the next pending node: unlink it from the chain
            node = std::move(pending);
            pending = std::move(const_cast<Value&>(node->front()).items);
        }
        if (node.use_count() != 1) {   // shared: another value still holds it, intact
            node.reset();
            continue;
        }
        auto& xs = const_cast<std::vector<Value>&>(*node);
        auto nested = std::find_if(xs.begin(), xs.end(), [](const Value& v) { return v.items != nullptr; });
        if (nested == xs.end()) {   // flat: destroying it recurses no further
            node.reset();
            continue;
        }
        std::swap(xs.front().items, nested->items);
        Items child = std::move(xs.front().items);
        xs.front().items = std::move(pending);   // the chain goes through the slot just emptied
        pending = std::move(node);
        node = std::move(child);
    }
}

namespace {

// One level of `==`: scalars compared, a list's or a record's elements handed to `inner`.
template <typename Inner>
bool equal_level(const Value& a, const Value& b, Inner inner) {
    if (a.is_numeric() && b.is_numeric()) return compare_numbers(a, b) == 0;
    if (a.kind != b.kind) return false;
    switch (a.kind) {
        case Kind::none: return true;
        case Kind::boolean: return a.boolean == b.boolean;
        case Kind::string: return a.text == b.text;
        case Kind::enumeration: return a.ref == b.ref && a.member == b.member;
        case Kind::behaviour: return a.ref == b.ref;
        case Kind::bin: return a.bins == b.bins && a.ref == b.ref;
        case Kind::record:
        case Kind::list: {
            if (a.items->size() != b.items->size()) return false;
            for (std::size_t i = 0; i < a.items->size(); ++i)
                if (!inner((*a.items)[i], (*b.items)[i])) return false;
            return true;
        }
        default: return false;  // distributions compare by identity only, and never in the language
    }
}

// Past this depth the pairs still to compare go on a list instead of the stack: a value a run
// builds step by step may nest as deep as the run is long. Shallower, nothing is allocated.
constexpr int max_equal_recursion = 256;

bool equal_deep(const Value& a, const Value& b) {
    std::vector<std::pair<const Value*, const Value*>> todo{{&a, &b}};
    while (!todo.empty()) {
        const auto [x, y] = todo.back();
        todo.pop_back();
        if (!equal_level(*x, *y, [&](const Value& p, const Value& q) {
                todo.emplace_back(&p, &q);
                return true;
            }))
            return false;
    }
    return true;
}

bool equal_at(const Value& a, const Value& b, int depth) {
    if (depth >= max_equal_recursion) return equal_deep(a, b);
    return equal_level(a, b, [&](const Value& p, const Value& q) { return equal_at(p, q, depth + 1); });
}

}  // namespace

bool equal(const Value& a, const Value& b) { return equal_at(a, b, 0); }

namespace {

// Why a number that is not finite is a fault, in words a reader of an explanation follows.
std::string not_finite(double x) {
    return std::isnan(x) ? "the result is not a number (nan)"
                         : fmt::format("the result is too large for a number ({})", x > 0 ? "inf" : "-inf");
}

}  // namespace

Evaluator::Evaluator(const Program& program) : Evaluator(program, program.graph) {}

Evaluator::Evaluator(const Program& program, const Graph& graph) : p_(program), g_(graph) {
    locals_.resize(g_.local_slots);
    cache_.resize(g_.cache_slots);
    cache_epoch_.assign(g_.cache_slots, 0);
}

void Evaluator::begin_decision(const std::vector<Value>& inputs, const std::vector<double>& traits) {
    inputs_ = &inputs;
    traits_ = &traits;
    decision_epoch_ = candidate_epoch_ + 1;
    candidate_epoch_ = decision_epoch_;
    fault_.reset();
    decision_spent_ = 0;
    begin_budget("decision");
}

bool Evaluator::charge(std::uint64_t n, NodeId id) {
    spent_ += n;
    if (spent_ <= limit_) return true;
    over_budget(id);
    return false;
}

Value Evaluator::over_budget(NodeId id) {
    if (outer_of_ && limit_ < max_operations)
        return fail(id, fmt::format("the {} needs more than its budget of {} operations", outer_of_, outer_limit_));
    return fail(id, fmt::format("the {} needs more than its budget of {} operations", budget_of_, max_operations));
}

bool Evaluator::string_fits(std::size_t bytes, NodeId id) {
    if (bytes > max_string_bytes) {
        fail(id, fmt::format("a string of {} bytes; the limit is {} bytes (1 MiB)", bytes, max_string_bytes));
        return false;
    }
    return charge(bytes / string_bytes_per_operation, id);
}

void Evaluator::begin_candidate(std::uint32_t behaviour) {
    candidate_ = behaviour;
    ++candidate_epoch_;
    tests_.clear();
    // Each candidate its own budget: one that spends without end fails alone, and the others are
    // still rated (their rules above all), while the decision's budget lasts.
    decision_spent_ += spent_;
    begin_budget("candidate's rating", "decision", max_decision_operations, decision_spent_);
}

void Evaluator::begin_explanation(std::uint32_t behaviour) {
    candidate_ = behaviour;
    ++candidate_epoch_;
    tests_.clear();
    // Asked for after the decision: a budget of its own, so that the order in which explanations
    // are asked for changes none of them.
    begin_budget("candidate's rating");
}

void Evaluator::set_local(std::uint32_t slot, Value v) { locals_[slot] = std::move(v); }

Value Evaluator::fail(NodeId id, std::string message) {
    if (!fault_) fault_ = Fault{id, std::move(message), std::nullopt};
    return Value::none();
}

namespace {

bool finite_or_fault(double x) { return std::isfinite(x); }

}  // namespace

Value Evaluator::arith(const Node& n, NodeId id) {
    const Value a = eval(n.a);
    const Value b = eval(n.b);
    if (fault_) return Value::none();
    if (n.op == Op::add && a.kind == Kind::string) {
        if (!string_fits(a.text.size() + b.text.size(), id)) return Value::none();
        return Value::of_string(a.text + b.text);
    }
    if (n.op == Op::add && a.kind == Kind::list) {
        if (!charge(std::min<std::uint64_t>(a.items->size() + b.items->size(), max_operations + 1), id)) return Value::none();
        ListPool::Items items = new_items();
        items->reserve(a.items->size() + b.items->size());
        items->insert(items->end(), a.items->begin(), a.items->end());
        items->insert(items->end(), b.items->begin(), b.items->end());
        return Value::of_items(std::move(items));
    }
    if (!a.is_numeric() || !b.is_numeric()) return fail(id, "arithmetic on a value that is not a number");
    if (a.kind == Kind::integer && b.kind == Kind::integer && n.op != Op::div) {
        std::int64_t r = 0;
        bool overflow = false;
        switch (n.op) {
            case Op::add: overflow = __builtin_add_overflow(a.integer, b.integer, &r); break;
            case Op::sub: overflow = __builtin_sub_overflow(a.integer, b.integer, &r); break;
            case Op::mul: overflow = __builtin_mul_overflow(a.integer, b.integer, &r); break;
            case Op::mod:
                if (b.integer == 0) return fail(id, "integer remainder by zero");
                // Every int leaves 0 by -1; C++'s INT64_MIN % -1 would trap (SIGFPE), as its quotient overflows.
                if (b.integer == -1) break;
                // Python's %: the result has the sign of the divisor.
                r = a.integer % b.integer;
                if (r != 0 && ((r < 0) != (b.integer < 0))) r += b.integer;
                break;
            default: break;
        }
        if (overflow) {
            const char* op = n.op == Op::add ? "+" : n.op == Op::sub ? "-" : "*";
            return fail(id, fmt::format("integer overflow: {} {} {} does not fit in an int", a.integer, op, b.integer));
        }
        return Value::of_int(r);
    }
    const double x = a.as_double(), y = b.as_double();
    double r = 0;
    switch (n.op) {
        case Op::add: r = x + y; break;
        case Op::sub: r = x - y; break;
        case Op::mul: r = x * y; break;
        case Op::div:
            if (y == 0) return fail(id, "division by zero");
            r = x / y;
            break;
        case Op::mod:
            if (y == 0) return fail(id, "remainder by zero");
            r = std::fmod(x, y);
            if (r != 0 && ((r < 0) != (y < 0))) r += y;
            break;
        default: break;
    }
    if (!finite_or_fault(r)) return fail(id, not_finite(r));
    return Value::of_number(r);
}

Value Evaluator::compare(const Node& n, NodeId id) {
    const Value a = eval(n.a);
    const Value b = eval(n.b);
    if (fault_) return Value::none();
    if (n.op == Op::eq) return Value::of_bool(equal(a, b));
    if (n.op == Op::ne) return Value::of_bool(!equal(a, b));
    if (a.kind == Kind::threshold || b.kind == Kind::threshold) return test_threshold(n, id, a, b);
    if (!a.is_numeric() || !b.is_numeric()) return fail(id, "comparison of a value that is not a number");
    const std::partial_ordering c = compare_numbers(a, b);
    return Value::of_bool(n.op == Op::lt ? c < 0 : n.op == Op::le ? c <= 0 : n.op == Op::gt ? c > 0 : c >= 0);
}

namespace {

bool ordered(Op op, std::partial_ordering c) {
    return op == Op::lt ? c < 0 : op == Op::le ? c <= 0 : op == Op::gt ? c > 0 : c >= 0;
}

}  // namespace

bool ThresholdTest::holds_at(double threshold_value) const {
    const Value q = Value::of_number(quantity), t = Value::of_number(threshold_value);
    return ordered(op, threshold_left ? compare_numbers(t, q) : compare_numbers(q, t));
}

Value Evaluator::test_threshold(const Node& n, NodeId id, const Value& a, const Value& b) {
    const Value& t = a.kind == Kind::threshold ? a : b;
    const Value& q = a.kind == Kind::threshold ? b : a;
    if (a.kind == Kind::threshold && b.kind == Kind::threshold) {   // trait against trait
        const Value x = eval(p_.thresholds.at(a.ref));
        if (fault_) {
            fault_->threshold = a.ref;
            return Value::none();
        }
        const Value y = eval(p_.thresholds.at(b.ref));
        if (fault_) {
            fault_->threshold = b.ref;
            return Value::none();
        }
        ThresholdTest test{a.ref, n.op, true, y.as_double(), x.as_double(), false, b.ref};
        test.result = test.holds_at(test.value);
        tests_.push_back(test);
        return Value::of_bool(test.result);
    }
    if (!q.is_numeric()) return fail(id, "comparison of a value that is not a number");
    // Computed here, when the evaluator first needs it: a threshold it never compares with cannot
    // fault, and one that does faults where it is written, for the governor to name.
    const Value x = eval(p_.thresholds.at(t.ref));
    if (fault_) {
        fault_->threshold = t.ref;
        return Value::none();
    }
    ThresholdTest test{t.ref, n.op, &t == &a, q.as_double(), x.as_double(), false, std::nullopt};
    test.result = test.holds_at(test.value);
    tests_.push_back(test);
    return Value::of_bool(test.result);
}

const Value* Evaluator::peek(NodeId id) {
    if (fault_) return nullptr;
    const Node& n = g_.nodes[id];
    const Value* v = nullptr;
    switch (n.op) {
        case Op::constant: v = &n.constant; break;
        case Op::input: v = &(*inputs_)[n.a]; break;
        case Op::local: v = &locals_[n.slot]; break;
        case Op::state: v = &(*state_)[n.slot]; break;
        case Op::shared:
            if (cache_epoch_[n.slot] == (n.per_candidate ? candidate_epoch_ : decision_epoch_)) v = &cache_[n.slot];
            break;
        default: break;
    }
    // What eval() would check and charge for this node, which needs no evaluation below it.
    if (!v || depth_ >= max_depth || spent_ + 1 > limit_) return nullptr;
    ++spent_;
    return v;
}

Value Evaluator::match(const Node& n, NodeId id) {
    Value copied;
    const Value* stored = peek(n.a);   // read in place: the arms only compare with it
    if (!stored) copied = eval(n.a);
    const Value& subject = stored ? *stored : copied;
    if (fault_) return Value::none();
    for (std::uint32_t i = n.b; i < n.b + n.c; ++i) {
        const Arm& arm = g_.arms[i];
        for (const Pattern& p : arm.patterns) {
            const bool hit = p.kind == Pattern::Kind::wildcard || (p.kind == Pattern::Kind::none && subject.kind == Kind::none) ||
                             (p.kind == Pattern::Kind::value && subject.kind != Kind::none && equal(subject, p.value));
            if (!hit) continue;
            if (branches_) branches_->branch(id, i - n.b);
            return eval(arm.value);
        }
    }
    return fail(id, "no arm of the match applies");
}

Value Evaluator::reduce(const Node& n, NodeId id) {
    const Value source = eval(n.a);
    if (fault_) return Value::none();
    const reductions::Reduction& reduction = reductions::at(n.b);
    if (n.c != no_node && source.kind == Kind::dist) {
        if (std::optional<Value> v = reduce_by_kernel(n, source)) return *v;
    }
    const NodeId body = n.args[0], where = n.args[1];
    std::size_t count = 0;
    if (source.kind == Kind::dist) count = source.bins->mass.size();
    else if (source.kind == Kind::list) count = source.items->size();
    else return fail(id, "a reduction over a value that is neither a distribution nor a list");
    auto element = [&](std::size_t i) {
        if (source.kind == Kind::list) return (*source.items)[i];
        Value bin;
        bin.kind = Kind::bin;
        bin.bins = source.bins;
        bin.ref = static_cast<std::uint32_t>(i);
        return bin;
    };
    reductions::State state;
    reduction.start(state, lists_);
    for (std::size_t i = 0; i < count; ++i) {
        Value x = element(i);
        set_local(n.slot, x);
        if (where != no_node) {
            const Value keep = eval(where);
            if (fault_) return Value::none();
            if (!keep.boolean) continue;
        }
        Value v = eval(body);
        if (fault_) return Value::none();
        if (const char* fault = reduction.step(state, std::move(v), x)) return fail(id, fault);
    }
    std::string fault;
    Value result = reduction.finish(state, source.kind == Kind::list, fault);
    if (!fault.empty()) return fail(id, std::move(fault));
    return result;
}

// `iterate x = init up to c { body }`: the first round whose value equals x's, or the value after
// c rounds. Each round is charged one operation besides its body's, so the budget bounds it.
Value Evaluator::iterate(const Node& n, NodeId id) {
    Value x = eval(n.a);
    for (NodeId round = 0; round < n.c && !fault_; ++round) {
        if (++spent_ > limit_) return over_budget(id);
        set_local(n.slot, x);
        Value next = eval(n.b);
        if (fault_) break;
        if (equal(next, x)) return next;
        x = std::move(next);
    }
    if (fault_) return Value::none();
    return x;
}

std::optional<Value> Evaluator::reduce_by_kernel(const Node& n, const Value& source) {
    const Kernel& k = g_.kernels[n.c];
    const std::uint32_t r = n.b;
    // Where the walk could run out of budget or depth inside the reduction, it is the walk's to say.
    if (depth_ + k.height >= max_depth || spent_ + k.cost * source.bins->mass.size() > limit_) return std::nullopt;
    KernelResult result;
    if (k.pure) {   // a function of the bins alone: computed once per distribution
        const KernelMemo::Key key{n.c, source.bins.get()};
        auto it = kernel_memo_.results.find(key);
        if (it == kernel_memo_.results.end()) {
            result = run_kernel(k, r, *source.bins, nullptr);
            if (!result.ok) return std::nullopt;
            if (kernel_memo_.results.size() >= KernelMemo::limit) kernel_memo_.results.clear();
            it = kernel_memo_.results.emplace(key, KernelMemo::Entry{source.bins, result}).first;
        }
        result = it->second.result;
    } else {
        std::array<double, 16> invariants{};
        if (k.invariants.size() > invariants.size()) return std::nullopt;
        for (std::size_t i = 0; i < k.invariants.size(); ++i) {
            const Node& leaf = g_.nodes[k.invariants[i]];
            if (leaf.op == Op::trait) {
                invariants[i] = (*traits_)[leaf.a];
                continue;
            }
            const Value& v = leaf.op == Op::input ? (*inputs_)[leaf.a] : locals_[leaf.slot];
            if (v.kind == Kind::number) invariants[i] = v.number;
            else if (v.kind == Kind::integer && std::abs(v.integer) < (std::int64_t{1} << 53)) invariants[i] = static_cast<double>(v.integer);
            else return std::nullopt;
        }
        result = run_kernel(k, r, *source.bins, invariants.data());
        if (!result.ok) return std::nullopt;
    }
    std::optional<Value> v = reductions::at(r).kernel_finish(result.state, source);
    if (v) spent_ += result.cost;   // else the walk runs and spends it
    return v;
}

// A built-in's view of the evaluator, for the call at node `id`.
class Evaluator::NativeCall final : public builtins::Call {
public:
    NativeCall(Evaluator& ev, NodeId id, std::span<const Value> args, const std::string& text)
        : Call(args, text), ev_(ev), id_(id) {}

    Value fail(std::string message) override { return ev_.fail(id_, std::move(message)); }
    Value number(double x) override {
        if (!std::isfinite(x)) return ev_.fail(id_, not_finite(x));
        return Value::of_number(x);
    }
    bool string_fits(std::size_t bytes) override { return ev_.string_fits(bytes, id_); }
    std::string to_text(const Value& v) const override { return ev_.to_text(v); }
    std::string pylist(const Value& list) const override { return ev_.pylist(list); }
    const Program& program() const override { return ev_.p_; }
    builtins::BinsCache& bins_cache() override { return ev_.bins_cache_; }
    ListPool::Items new_list(std::size_t elements) override {
        // More elements than a whole budget's operations can never be paid for: charge just past it.
        if (!ev_.charge(std::min<std::uint64_t>(elements, max_operations + 1), id_)) return nullptr;
        return ev_.new_items();
    }
    num::PythonRandom* random() override { return ev_.random_; }

private:
    Evaluator& ev_;
    NodeId id_;
};

static_assert(Evaluator::max_string_bytes == builtins::max_string_bytes);
static_assert(Evaluator::string_bytes_per_operation == builtins::string_bytes_per_operation);

Value Evaluator::native(const Node& n, NodeId id) {
    // The arguments go on the evaluator's own stack of them, which keeps its capacity: a call
    // allocates nothing. A call among the arguments pushes and pops above this one's.
    const std::size_t base = arguments_.size();
    for (NodeId arg : n.args) {
        Value v = arg == no_node ? Value::none() : eval(arg);
        if (fault_) {
            arguments_.resize(base);
            return Value::none();
        }
        arguments_.push_back(std::move(v));
    }
    NativeCall call(*this, id, std::span<const Value>(arguments_.data() + base, n.args.size()), n.text);
    Value result = builtins::at(n.b).evaluate(call);
    arguments_.resize(base);
    return result;
}

bool Evaluator::eval_args(const Node& n, std::vector<Value>& out) {
    out.reserve(n.args.size());
    for (NodeId a : n.args) {
        out.push_back(eval(a));
        if (fault_) return false;
    }
    return true;
}

Value Evaluator::eval(NodeId id) {
    if (fault_) return Value::none();
    const auto frame = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
    if (depth_ == 0) stack_base_ = frame;
    if (depth_ >= max_depth || stack_base_ - frame > max_stack_bytes) return too_deep(id);
    if (++spent_ > limit_) return over_budget(id);
    ++depth_;
    Value v = eval_node(id);
    --depth_;
    return v;
}

Value Evaluator::too_deep(NodeId id) {
    return fail(id, depth_ >= max_depth ? fmt::format("the evaluation nests more than {} deep", max_depth)
                                        : fmt::format("the evaluation nests too deep for the stack ({} MiB)", max_stack_bytes >> 20));
}

// The rarer operations, out of eval_node: each its own frame, so that the frame every level of a
// deep evaluation pays for stays small (see the header).
Value Evaluator::negate(const Node& n, NodeId id) {
    const Value a = eval(n.a);
    if (fault_) return Value::none();
    if (a.kind == Kind::integer) {
        if (a.integer == INT64_MIN) return fail(id, "integer overflow: -(-9223372036854775808) does not fit in an int");
        return Value::of_int(-a.integer);
    }
    return Value::of_number(-a.number);
}

Value Evaluator::bin_field(const Node& n) {
    const Value b = eval(n.a);
    if (fault_) return Value::none();
    if (b.kind == Kind::none) return Value::none();
    const num::Bins& bins = *b.bins;
    switch (n.b) {
        case 0: return Value::of_int(b.ref);
        case 1: return Value::of_number(bins.lo[b.ref]);
        case 2: return Value::of_number(bins.hi[b.ref]);
        case 3: return Value::of_number(bins.mid[b.ref]);
        default: return Value::of_number(bins.mass[b.ref]);
    }
}

Value Evaluator::index(const Node& n, NodeId id) {
    const Value l = eval(n.a);
    const Value i = eval(n.b);
    if (fault_) return Value::none();
    // As in Python, a negative index counts from the end: -1 is the last element.
    const auto size = static_cast<std::int64_t>(l.items->size());
    const std::int64_t k = i.integer < 0 ? i.integer + size : i.integer;
    if (k < 0 || k >= size) return fail(id, fmt::format("index {} is out of range for a list of {}", i.integer, size));
    return (*l.items)[static_cast<std::size_t>(k)];
}

Value Evaluator::aggregate(const Node& n) {   // a list or a record
    ListPool::Items items = new_items();
    if (!eval_args(n, *items)) return Value::none();
    // A record's b is its type, for its field names.
    return Value::of_items(std::move(items), n.op == Op::list ? Kind::list : Kind::record, n.op == Op::record ? n.b : 0);
}

Value Evaluator::host(const Node& n, NodeId id) {
    std::vector<Value> args;
    if (!eval_args(n, args)) return Value::none();
    return host_->call(static_cast<HostFn>(n.b), std::move(args), id);
}

Value Evaluator::eval_node(NodeId id) {
    const Node& n = g_.nodes[id];
    switch (n.op) {
        case Op::constant: return n.constant;
        case Op::input: return (*inputs_)[n.a];
        case Op::candidate: return Value::of_behaviour(candidate_);
        case Op::trait:
            if (n.b != no_node) return Value::of_enum(n.b, static_cast<std::uint32_t>((*traits_)[n.a]));   // an enum trait's level
            return Value::of_number((*traits_)[n.a]);
        case Op::local: return locals_[n.slot];
        case Op::shared: {
            const std::uint32_t epoch = n.per_candidate ? candidate_epoch_ : decision_epoch_;
            if (cache_epoch_[n.slot] == epoch) return cache_[n.slot];
            Value v = eval(n.a);
            if (fault_) return Value::none();
            cache_[n.slot] = v;
            cache_epoch_[n.slot] = epoch;
            return v;
        }
        case Op::neg: return negate(n, id);
        case Op::not_: {
            const Value a = eval(n.a);
            return fault_ ? Value::none() : Value::of_bool(!a.boolean);
        }
        case Op::add:
        case Op::sub:
        case Op::mul:
        case Op::div:
        case Op::mod: return arith(n, id);
        case Op::eq:
        case Op::ne:
        case Op::lt:
        case Op::le:
        case Op::gt:
        case Op::ge: return compare(n, id);
        case Op::and_: {
            const Value a = eval(n.a);
            if (fault_ || !a.boolean) return Value::of_bool(false);
            return Value::of_bool(eval(n.b).boolean);
        }
        case Op::or_: {
            const Value a = eval(n.a);
            if (fault_) return Value::none();
            if (a.boolean) return Value::of_bool(true);
            return Value::of_bool(eval(n.b).boolean);
        }
        case Op::coalesce: {
            Value a = eval(n.a);
            if (fault_) return Value::none();
            if (a.kind != Kind::none) return a;
            return eval(n.b);
        }
        case Op::cond: {
            const Value c = eval(n.a);
            if (fault_) return Value::none();
            if (branches_) branches_->branch(id, c.boolean ? 0 : 1);
            return eval(c.boolean ? n.b : n.c);
        }
        case Op::let: {
            Value v = eval(n.a);
            if (fault_) return Value::none();
            set_local(n.slot, std::move(v));
            return eval(n.b);
        }
        case Op::match: return match(n, id);
        case Op::field: {
            if (const Value* stored = peek(n.a)) {   // a record kept by an input, a def or a local: not copied
                if (stored->kind == Kind::none) return Value::none();
                return (*stored->items)[n.b];
            }
            const Value r = eval(n.a);
            if (fault_) return Value::none();
            if (r.kind == Kind::none) return Value::none();  // a field of an optional record is optional
            return (*r.items)[n.b];
        }
        case Op::bin_field: return bin_field(n);
        case Op::index: return index(n, id);
        case Op::list:
        case Op::record: return aggregate(n);
        case Op::native: return native(n, id);
        case Op::reduce: return reduce(n, id);
        case Op::iterate: return iterate(n, id);
        case Op::state: return (*state_)[n.slot];
        case Op::host: return host(n, id);
    }
    return fail(id, "unknown node");
}

}  // namespace ethos::graph
