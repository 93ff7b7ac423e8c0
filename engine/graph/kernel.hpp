// A reduction over a distribution's bins as a loop of doubles. `max(b in m where b.lo < 0.0:
// abs(b.mass * b.mid))` walked as a tree copies a value per node per bin; lowered to a kernel it
// is a few instructions over the bin arrays. A kernel is a fast path only: it gives exactly the
// value and the operation count the tree walk gives, and wherever the walk could fault (a result
// that is not finite, a division by zero, a NaN key, no element) it stops and the walk is run
// instead, so that the fault and its place are the walk's.
//
// What a kernel can hold: the bin fields of the element, numeric constants, loop-invariant leaves
// (an input, a trait, a local other than the element), + - * /, negation, comparisons, and, or,
// not, and the built-ins that have a `scalar` form (builtins::Builtin::scalar). Anything else
// leaves the reduction to the walk.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/numerics/distribution.hpp"
#include "engine/reductions/registry.hpp"

namespace ethos::graph {

struct Graph;                           // graph.hpp, which holds the kernels

struct KernelOp {
    enum class Code : std::uint8_t {
        column,      // push the element's bin field `column` (0 index, 1 lo, 2 hi, 3 mid, 4 mass)
        constant,    // push `number`
        invariant,   // push invariants[slot] (evaluated once, before the loop)
        add, sub, mul, div, neg, scalar,
        lt, le, gt, ge, eq, ne, not_,
        and_, or_,   // short-circuit: on false (and) / true (or) keep it and go to `jump`; else pop
    } code = Code::constant;
    std::uint8_t column = 0;
    std::uint32_t slot = 0;
    std::uint32_t jump = 0;
    std::uint32_t cost = 1;        // the nodes the walk evaluates for it
    double number = 0;
    double (*scalar)(double) = nullptr;
};

struct Kernel {
    std::vector<KernelOp> where;   // empty when the reduction has no filter
    std::vector<KernelOp> body;
    std::vector<std::uint32_t> invariants;   // the nodes of the leaves read once per run of the kernel
    std::uint32_t height = 0;         // the deepest nesting of evaluations the walk makes in it
    std::uint32_t cost = 0;           // every instruction's cost: the most one element can spend
    bool pure = false;                // a function of the bins alone (no invariant)
};

// The kernel of reduction node `id`, when it has one.
std::optional<Kernel> compile_kernel(const Graph& graph, std::uint32_t id);

// Gives every reduction of `graph` that has a kernel its kernel (Node::c is its index).
void compile_kernels(Graph& graph);

// The outcome of running a kernel over some bins.
struct KernelResult {
    bool ok = false;           // false: run the walk instead
    reductions::KernelState state;   // what the reduction's kernel_finish reads
    std::uint64_t cost = 0;    // the operations the walk would have spent in the body and filter
};

// Runs `k` as reduction `r` (its index in reductions::all()) over `bins`, with the invariants'
// values (numbers; an int within ±2^53). Never faults.
KernelResult run_kernel(const Kernel& k, std::uint32_t r, const num::Bins& bins, const double* invariants);

}  // namespace ethos::graph
