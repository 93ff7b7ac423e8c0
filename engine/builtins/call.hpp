// What a built-in's evaluation sees: its evaluated arguments and what of the evaluator it may use
// (faults, string limits, how values are shown, the program's enums and behaviours, the cache of
// discretised distributions). The evaluator implements it (graph/evaluator.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "engine/graph/graph.hpp"
#include "engine/graph/list_pool.hpp"

namespace ethos::num {
class PythonRandom;
}

namespace ethos::builtins {

// discretise is pure and costly (one CDF per bin edge) while its arguments repeat from one
// decision to the next: its results are kept, a bounded number of them.
using BinsKey = std::array<double, 9>;
using BinsCache = std::map<BinsKey, std::shared_ptr<const num::Bins>>;
inline constexpr std::size_t bins_cache_limit = 4096;
// The longest string an evaluation may make (Evaluator::max_string_bytes).
inline constexpr std::size_t max_string_bytes = std::size_t{1} << 20;
// …and what making one costs: an operation per this many bytes (Evaluator::string_bytes_per_operation).
inline constexpr std::size_t string_bytes_per_operation = 16;

class Call {
public:
    Call(std::span<const graph::Value> arguments, std::string_view kept) : args(arguments), text(kept) {}

    std::span<const graph::Value> args;
    std::string_view text;   // what the compiler kept of a keyword argument (a rounding mode, `density`)

    // A fault of this call: the evaluation stops, and the message is shown with the call's place.
    virtual graph::Value fail(std::string message) = 0;
    // `x` as a number, or a fault when it is not finite.
    virtual graph::Value number(double x) = 0;
    // Whether a string of `bytes` may be made (else a fault).
    virtual bool string_fits(std::size_t bytes) = 0;
    virtual std::string to_text(const graph::Value& v) const = 0;
    virtual std::string pylist(const graph::Value& list) const = 0;
    virtual const graph::Program& program() const = 0;
    virtual BinsCache& bins_cache() = 0;
    // An empty element vector for a list the built-in makes (Value::of_items), once `elements`
    // of them are paid for from the evaluation's budget (one operation each); null, with a fault,
    // when the budget cannot pay.
    virtual graph::ListPool::Items new_list(std::size_t elements) = 0;
    // The generator of the run being evaluated (a world's, seeded by its scenario or --seed), or
    // null where there is none: a run without a seed, and every evaluation outside a running world.
    virtual num::PythonRandom* random() = 0;

protected:
    ~Call() = default;
};

}  // namespace ethos::builtins
