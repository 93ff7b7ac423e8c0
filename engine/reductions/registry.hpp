// The reductions of the policy language (`sum(x in xs where c: e)`), one entry each: the name, how
// the checker types the body and the result, how the walk evaluates it (a state, a step per
// element, a finish), how a kernel runs it over a distribution's bins as doubles (graph/kernel.hpp),
// what the trait analysis may assume of it, and its line of documentation. The checker, the
// compiler, the evaluator, the kernels, the trait analysis and docs/language.md all read this one
// table. Adding a reduction is one entry in registry.cpp.
//
// One layer with engine/graph (tests/layers_test.cpp): the graph's evaluator and kernels call the
// entries, and the entries work on the graph's values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "engine/graph/list_pool.hpp"
#include "engine/graph/value.hpp"

namespace ethos::reductions {

// What the body must be (the checker's rule).
enum class Body : std::uint8_t {
    boolean,   // a bool
    numeric,   // an int or a number, named in a diagnostic as "the body of `NAME`"
    any,       // any type
};

// What the reduction gives (the checker's rule).
enum class Result : std::uint8_t {
    integer,          // an int
    boolean,          // a bool
    body,             // the body's type
    body_or_none,     // the body's type; over a list, optional (an empty list gives `none`)
    element_or_none,  // the element's type (a bin over a distribution); over a list, optional
    list_of_body,     // a list of the body's type
};

// What the trait analysis (analysis/trait_use.cpp) may assume when a trait reaches the body.
enum class Monotone : std::uint8_t {
    opaque,    // nothing
    in_body,   // non-decreasing in the body while the source and the filter do not depend on a trait
};

// The walk's state between elements.
struct State {
    graph::Value acc;                // the running value: a total, a count, a truth, the best key so far
    graph::Value element;            // the element of the best key
    bool seen = false;               // an element has passed the filter
    graph::ListPool::Items items;    // the values collected
};

// The state before the first element (`pool` gives the vector of a collected list).
using Start = void (*)(State&, graph::ListPool& pool);
// One element that passed the filter: its body's value `v` and the element itself. A fault's
// message, or nullptr.
using Step = const char* (*)(State&, graph::Value&& v, const graph::Value& element);
// The result once every element is stepped, or a fault's message in `fault` (the value is then
// unused). `over_list`: the source is a list, not a distribution.
using Finish = graph::Value (*)(State&, bool over_list, std::string& fault);

// A kernel's state, in doubles (a bool is 0 or 1).
struct KernelState {
    double acc = 0;
    std::uint32_t at = 0;            // the bin of the best key
    bool seen = false;
};
// One bin's body value `v` (bin `i`); false when the walk must run instead (where it would fault).
using KernelStep = bool (*)(KernelState&, double v, std::uint32_t i);
// The result from the kernel's state, over the distribution `source`; nothing when the walk must
// run instead.
using KernelFinish = std::optional<graph::Value> (*)(const KernelState&, const graph::Value& source);

struct Reduction {
    std::string_view name;
    Body body = Body::numeric;
    Result result = Result::body;
    Start start = nullptr;
    Step step = nullptr;
    Finish finish = nullptr;
    // The kernel form, exactly the walk wherever it gives a result: both null when the reduction
    // never runs as a kernel.
    double kernel_start = 0;
    KernelStep kernel_step = nullptr;
    KernelFinish kernel_finish = nullptr;
    Monotone monotone = Monotone::opaque;
    std::string_view signature;      // as the documentation shows it
    std::string_view doc;            // one line: what it gives, and when it is a fault

    bool kernel() const { return kernel_step != nullptr; }
};

// Every entry, in the order of the table; an entry's index is what a graph node keeps.
std::span<const Reduction> all();
const Reduction& at(std::uint32_t index);
// The reduction called `name`, if any.
std::optional<std::uint32_t> find(std::string_view name);
// "sum, max, …": every name, in the table's order.
std::string names();

// The section of docs/language.md between its markers, generated from the table.
std::string reference_section();
inline constexpr std::string_view reference_begin = "<!-- reductions: generated from engine/reductions/registry.cpp -->\n";
inline constexpr std::string_view reference_end = "<!-- end of reductions -->\n";

}  // namespace ethos::reductions
