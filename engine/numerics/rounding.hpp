// Rounding to a number of decimal digits, with the mode written in the policy. Two modes matter
// for fidelity with the reference: Python's round(x, d) (`half_even`, decided on the exact binary
// value) and numpy's round (`half_even_scaled`, rint(x·10^d)/10^d on the scaled double).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace ethos::num {

enum class Rounding {
    half_even,         // Python round(): round half to even on the exact decimal expansion of x
    half_even_scaled,  // numpy round(): rint(x * 10^d) / 10^d, ties to even on the scaled double
    half_up,           // ties toward +infinity, on the exact value
    half_away,         // ties away from zero, on the exact value
    toward_zero,
    floor,
    ceil,
};

struct RoundingName {
    std::string_view name;   // as a policy writes it: `round(x, 2, half_even)`
    Rounding mode;
};

// Every mode by its name, in the order the documentation lists them: the one table that both the
// checker (which names may be written) and the evaluator (what each means) read.
std::span<const RoundingName> rounding_names();
std::optional<Rounding> rounding_from_name(std::string_view name);

// x rounded to `digits` decimal places (digits may be negative: tens, hundreds, …). The result is
// the double nearest to the rounded decimal. NaN and ±inf are returned unchanged.
double round_to(double x, int digits, Rounding mode);
// The same, always decided on the exact decimal expansion of x (big-number arithmetic, which
// allocates). round_to computes it in doubles wherever that is exact, which is the common case
// (a few places, a moderate x); the tests hold the two equal.
double round_exactly(double x, int digits, Rounding mode);

}  // namespace ethos::num
