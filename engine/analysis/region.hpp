// Regions of character space: unions of boxes, one closed interval per trait. The traits are
// doubles when a governor runs, so closed bounds on doubles describe any set of characters
// exactly: "below 3" is [lo, 2.9999999999999996]. Each bound remembers why it is where it is.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/graph/graph.hpp"

namespace ethos::analysis {

inline constexpr std::int32_t no_reason = -1;   // the trait's declared range, or a fixed trait
// Set by tune only: where it asked, the characters on the two sides of the bound decide alike, so
// the box ends there but the set of boxes it belongs to goes on past it.
inline constexpr std::int32_t no_difference = -2;

struct Bound {
    double value = 0;
    std::int32_t why = no_reason;   // index into the explorer's constraints
};

struct Interval {
    Bound lo, hi;
    bool contains(double x) const { return lo.value <= x && x <= hi.value; }
};

struct Box {
    std::vector<Interval> traits;   // aligned with governor::Program::traits
    bool contains(const std::vector<double>& point) const;
};

// The traits' declared ranges.
Box whole_space(const std::vector<graph::TraitDesc>& traits);

// The next value after / before `x` that a trait can take: the next double, or the next integer.
double next_up(double x, bool integer);
double next_down(double x, bool integer);

// The point of [lo, hi] with the fewest decimal digits (an integer when there is one, the one
// nearest the middle), so that representatives read well: 4.93 rather than 4.9300000000000002.
double simple_point(double lo, double hi, bool integer);
std::vector<double> simple_point(const Box& box, const std::vector<graph::TraitDesc>& traits);

std::optional<Box> intersect(const Box& a, const Box& b);
std::vector<Box> intersect(const std::vector<Box>& a, const std::vector<Box>& b);

// Merges boxes that differ in one trait only and touch there, until none do; then sorts them by
// their lower corners. The union is unchanged.
void simplify(std::vector<Box>& boxes, const std::vector<graph::TraitDesc>& traits);

// For a predicate monotone on [lo, hi] that differs at the two ends: the last value (from lo)
// at which it still has its value at lo. Exact: bisection over the representable values.
template <typename Pred>
double breakpoint(double lo, double hi, bool integer, Pred pred);

}  // namespace ethos::analysis

#include "engine/analysis/region_impl.hpp"
