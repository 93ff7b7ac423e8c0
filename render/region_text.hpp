// Regions of character space and the reasons for their bounds, as text: shared by the renderers
// of `tune`, `sweep` and `lint`.
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/explorer.hpp"

namespace ethos::render {

// A bound value as short as it can be written exactly: `3`, `4.93`.
std::string number_text(double x);

// `[0, 4)`: closed where the bound itself is short, open at its neighbour where that is shorter
// (the set is the same: a trait is a double).
std::string interval_text(const analysis::Interval& i, bool integer);

// `caution [0, 4), safety [0, 10], boldness [4.93, 10]`; a one-point interval is
// written `caution 4`.
std::string box_text(const analysis::Box& box, const std::vector<graph::TraitDesc>& traits);

// The point as `caution 2, safety 8, boldness 6`.
std::string point_text(const std::vector<double>& point, const std::vector<graph::TraitDesc>& traits);

// Why a box has this bound: `caution < 4: at step 26 of case1, …`. `upper`: the box's upper
// bound (the box lies on the low side of the constraint's breakpoint).
std::string bound_reason(const analysis::Constraint& c, bool upper, const scenario::RunProgram& run,
                         const governor::Program& program);

// `caution < 4` or `caution ≥ 4.93`.
std::string bound_text(const analysis::Bound& b, bool upper, std::uint32_t trait, const std::vector<graph::TraitDesc>& traits);

// How `tune` shows a bound: with at most 6 significant digits. A bound that needs no more, or
// whose neighbour just outside needs no more (shown open: `[0, 3)`), is shown exactly; any other
// is rounded to 6 towards the inside of its box and marked: `≈4.51113`, so that every character
// of the box as shown is in the box. `upper`: the box's upper bound.
struct ShownBound {
    std::string text;
    bool closed = true;
};
ShownBound shown_bound(double value, bool upper, bool integer);

// As interval_text, box_text and bound_text, with the bounds as shown_bound shows them. An
// interval too thin for 6 digits to leave anything inside it is shown exactly.
std::string readable_interval_text(const analysis::Interval& i, bool integer);
std::string readable_box_text(const analysis::Box& box, const std::vector<graph::TraitDesc>& traits);
std::string readable_bound_text(const analysis::Bound& b, bool upper, std::uint32_t trait, const std::vector<graph::TraitDesc>& traits);

}  // namespace ethos::render
