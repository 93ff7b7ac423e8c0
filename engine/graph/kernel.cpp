#include "engine/graph/kernel.hpp"

#include <algorithm>
#include <cmath>

#include "engine/builtins/registry.hpp"
#include "engine/graph/graph.hpp"

namespace ethos::graph {

namespace {

// What an instruction leaves on the stack, as far as the compiler knows it.
enum class Static : std::uint8_t {
    number,    // a double: a bin's lo, hi, mid or mass, a number constant, a trait, arithmetic
    integer,   // an int, exact as a double: a bin's index, an int constant
    numeric,   // an invariant: an int or a number, seen when the kernel runs
    boolean,
};

// Below this an int is exactly a double, and a double comparison orders it as the walk does.
constexpr double exact_int = 9007199254740992.0;   // 2^53

class KernelCompiler {
public:
    KernelCompiler(const Graph& g, std::uint32_t element) : g_(g), element_(element) {}

    // Appends the instructions of `id` to `out`; nothing when it cannot be a kernel's.
    std::optional<Static> emit(NodeId id, std::vector<KernelOp>& out, std::uint32_t& height) {
        if (id == no_node) return std::nullopt;
        const Node& n = g_.nodes[id];
        std::uint32_t h = 0;
        std::optional<Static> t = emit_node(n, out, h);
        height = h + 1;
        return t;
    }

    std::vector<NodeId> invariants;

private:
    const Graph& g_;
    std::uint32_t element_;

    std::optional<Static> leaf(const Node& n, std::vector<KernelOp>& out, Static t) {
        KernelOp op;
        op.code = KernelOp::Code::invariant;
        op.slot = static_cast<std::uint32_t>(invariants.size());
        invariants.push_back(static_cast<NodeId>(&n - g_.nodes.data()));
        out.push_back(op);
        return t;
    }

    std::optional<Static> emit_node(const Node& n, std::vector<KernelOp>& out, std::uint32_t& h) {
        using C = KernelOp::Code;
        switch (n.op) {
            case Op::constant: {
                const Value& v = n.constant;
                KernelOp op;
                op.code = C::constant;
                if (v.kind == Kind::number) op.number = v.number;
                else if (v.kind == Kind::integer && std::fabs(static_cast<double>(v.integer)) < exact_int) op.number = static_cast<double>(v.integer);
                else if (v.kind == Kind::boolean) op.number = v.boolean ? 1.0 : 0.0;
                else return std::nullopt;
                out.push_back(op);
                return v.kind == Kind::number ? Static::number : v.kind == Kind::integer ? Static::integer : Static::boolean;
            }
            case Op::trait: return n.b != no_node ? std::nullopt : leaf(n, out, Static::number);   // an enum trait's member: the walk
            case Op::input: return leaf(n, out, Static::numeric);
            case Op::local: return n.slot == element_ ? std::nullopt : leaf(n, out, Static::numeric);
            case Op::bin_field: {
                const Node& of = g_.nodes[n.a];
                if (of.op != Op::local || of.slot != element_ || n.b > 4) return std::nullopt;
                KernelOp op;
                op.code = C::column;
                op.column = static_cast<std::uint8_t>(n.b);
                op.cost = 2;   // the field and the element
                out.push_back(op);
                h = 1;
                return n.b == 0 ? Static::integer : Static::number;
            }
            case Op::add: case Op::sub: case Op::mul: case Op::div: {
                const auto a = operand(n.a, out, h), b = operand(n.b, out, h);
                // int op int keeps the walk's int arithmetic (overflow, int results): not here.
                if (!a || !b || *a == Static::boolean || *b == Static::boolean || (*a != Static::number && *b != Static::number))
                    return std::nullopt;
                out.push_back(simple(n.op == Op::add ? C::add : n.op == Op::sub ? C::sub : n.op == Op::mul ? C::mul : C::div));
                return Static::number;
            }
            case Op::neg: {
                const auto a = operand(n.a, out, h);
                if (a != Static::number) return std::nullopt;
                out.push_back(simple(C::neg));
                return Static::number;
            }
            case Op::lt: case Op::le: case Op::gt: case Op::ge: case Op::eq: case Op::ne: {
                const auto a = operand(n.a, out, h), b = operand(n.b, out, h);
                if (!a || !b || *a == Static::boolean || *b == Static::boolean) return std::nullopt;
                static constexpr C codes[] = {C::eq, C::ne, C::lt, C::le, C::gt, C::ge};
                out.push_back(simple(codes[static_cast<int>(n.op) - static_cast<int>(Op::eq)]));
                return Static::boolean;
            }
            case Op::not_: {
                if (operand(n.a, out, h) != Static::boolean) return std::nullopt;
                out.push_back(simple(C::not_));
                return Static::boolean;
            }
            case Op::and_: case Op::or_: {
                if (operand(n.a, out, h) != Static::boolean) return std::nullopt;
                const std::size_t at = out.size();
                out.push_back(simple(n.op == Op::and_ ? C::and_ : C::or_));
                if (operand(n.b, out, h) != Static::boolean) return std::nullopt;
                out[at].jump = static_cast<std::uint32_t>(out.size());
                return Static::boolean;
            }
            case Op::native: {
                const builtins::Builtin& b = builtins::at(n.b);
                if (!b.scalar || n.args.size() != 1 || operand(n.args[0], out, h) != Static::number) return std::nullopt;
                KernelOp op = simple(C::scalar);
                op.scalar = b.scalar;
                out.push_back(op);
                return Static::number;
            }
            default: return std::nullopt;
        }
    }

    std::optional<Static> operand(NodeId id, std::vector<KernelOp>& out, std::uint32_t& h) {
        std::uint32_t child = 0;
        const auto t = emit(id, out, child);
        h = std::max(h, child);
        return t;
    }

    static KernelOp simple(KernelOp::Code c) {
        KernelOp op;
        op.code = c;
        return op;
    }
};

std::uint32_t total_cost(const std::vector<KernelOp>& ops) {
    std::uint32_t c = 0;
    for (const KernelOp& op : ops) c += op.cost;
    return c;
}

// One element through `ops`: false when the walk could fault on it.
bool run_ops(const std::vector<KernelOp>& ops, const num::Bins& bins, std::size_t i, const double* invariants, double& result,
             std::uint64_t& cost) {
    constexpr std::size_t depth = 64;
    double stack[depth];
    std::size_t top = 0;
    using C = KernelOp::Code;
    for (std::size_t pc = 0; pc < ops.size();) {
        const KernelOp& op = ops[pc++];
        cost += op.cost;
        switch (op.code) {
            case C::column:
                stack[top++] = op.column == 0   ? static_cast<double>(i)
                               : op.column == 1 ? bins.lo[i]
                               : op.column == 2 ? bins.hi[i]
                               : op.column == 3 ? bins.mid[i]
                                                : bins.mass[i];
                break;
            case C::constant: stack[top++] = op.number; break;
            case C::invariant: stack[top++] = invariants[op.slot]; break;
            case C::neg: stack[top - 1] = -stack[top - 1]; break;
            case C::not_: stack[top - 1] = stack[top - 1] != 0 ? 0.0 : 1.0; break;
            case C::scalar:
                stack[top - 1] = op.scalar(stack[top - 1]);
                if (!std::isfinite(stack[top - 1])) return false;
                break;
            case C::and_:
            case C::or_:
                if ((stack[top - 1] != 0) == (op.code == C::or_)) pc = op.jump;
                else --top;
                break;
            default: {
                const double y = stack[--top], x = stack[top - 1];
                double& r = stack[top - 1];
                switch (op.code) {
                    case C::add: r = x + y; break;
                    case C::sub: r = x - y; break;
                    case C::mul: r = x * y; break;
                    case C::div:
                        if (y == 0) return false;
                        r = x / y;
                        break;
                    case C::lt: r = x < y; break;
                    case C::le: r = x <= y; break;
                    case C::gt: r = x > y; break;
                    case C::ge: r = x >= y; break;
                    case C::eq: r = x == y; break;
                    default: r = x != y; break;
                }
                if (!std::isfinite(r)) return false;
            }
        }
        if (top == depth) return false;   // never, for a tree this size (see compile_kernel)
    }
    result = stack[0];
    return true;
}

}  // namespace

std::optional<Kernel> compile_kernel(const Graph& graph, NodeId id) {
    const Node& n = graph.nodes[id];
    if (n.op != Op::reduce || n.args.size() != 2) return std::nullopt;
    const reductions::Reduction& reduction = reductions::at(n.b);
    if (!reduction.kernel()) return std::nullopt;
    KernelCompiler c(graph, n.slot);
    Kernel k;
    std::uint32_t hw = 0, hb = 0;
    if (n.args[1] != no_node && c.emit(n.args[1], k.where, hw) != Static::boolean) return std::nullopt;
    const auto body = c.emit(n.args[0], k.body, hb);
    const bool logical = reduction.body == reductions::Body::boolean;
    if (!body || (logical ? *body != Static::boolean : *body != Static::number)) return std::nullopt;
    k.height = std::max(hw, hb);
    if (k.height >= 60) return std::nullopt;   // the stack of run_ops holds any tree below this
    k.invariants = std::move(c.invariants);
    k.cost = total_cost(k.where) + total_cost(k.body);
    k.pure = k.invariants.empty();
    return k;
}

void compile_kernels(Graph& graph) {
    for (NodeId id = 0; id < graph.nodes.size(); ++id) {
        if (graph.nodes[id].op != Op::reduce) continue;
        auto k = compile_kernel(graph, id);
        if (!k) continue;
        graph.nodes[id].c = static_cast<NodeId>(graph.kernels.size());
        graph.kernels.push_back(std::move(*k));
    }
}

KernelResult run_kernel(const Kernel& k, std::uint32_t r, const num::Bins& bins, const double* invariants) {
    KernelResult out;
    const reductions::Reduction& reduction = reductions::at(r);
    out.state.acc = reduction.kernel_start;
    const std::size_t count = bins.mass.size();
    for (std::size_t i = 0; i < count; ++i) {
        double keep = 1, v = 0;
        if (!k.where.empty()) {
            if (!run_ops(k.where, bins, i, invariants, keep, out.cost)) return out;
            if (keep == 0) continue;
        }
        if (!run_ops(k.body, bins, i, invariants, v, out.cost)) return out;
        if (!reduction.kernel_step(out.state, v, static_cast<std::uint32_t>(i))) return out;
    }
    out.ok = true;
    return out;
}

}  // namespace ethos::graph
