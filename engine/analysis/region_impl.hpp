// Template definitions for region.hpp.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace ethos::analysis {

namespace detail {

// Doubles mapped to unsigned integers in the same order (+0 and -0 neighbours).
inline std::uint64_t order_key(double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    return bits >> 63 ? ~bits : bits | (std::uint64_t{1} << 63);
}

inline double from_order_key(std::uint64_t k) {
    const std::uint64_t bits = k >> 63 ? k & ~(std::uint64_t{1} << 63) : ~k;
    return std::bit_cast<double>(bits);
}

}  // namespace detail

template <typename Pred>
double breakpoint(double lo, double hi, bool integer, Pred pred) {
    const bool at_lo = pred(lo);
    if (integer) {
        auto a = static_cast<std::int64_t>(lo), b = static_cast<std::int64_t>(hi);   // pred(a) == at_lo != pred(b)
        while (b - a > 1) {
            const std::int64_t m = a + (b - a) / 2;
            (pred(static_cast<double>(m)) == at_lo ? a : b) = m;
        }
        return static_cast<double>(a);
    }
    std::uint64_t a = detail::order_key(lo), b = detail::order_key(hi);
    while (b - a > 1) {
        const std::uint64_t m = a + (b - a) / 2;
        (pred(detail::from_order_key(m)) == at_lo ? a : b) = m;
    }
    return detail::from_order_key(a) + 0.0;   // + 0.0: never -0
}

}  // namespace ethos::analysis
