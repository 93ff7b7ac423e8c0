// Continuous distributions and their discretisation into bins, the language's `discretise`.
#pragma once

#include <vector>

#include "ethos/result.hpp"

namespace ethos::num {

enum class Family { gamma, normal, beta };

struct Continuous {
    Family family = Family::gamma;
    // gamma: shape, scale, loc; normal: mean, sd; beta: a, b, lo, hi (lo/hi default 0 and 1)
    double p[4] = {0, 0, 0, 1};
};

struct BinSpec {
    double from = 0, to = 0, width = 0;  // as written in the policy
    bool by_mass = true;                  // mass: CDF(hi) - CDF(lo); density: pdf(mid) * width
};

struct Bins {
    std::vector<double> lo, hi, mid, mass;  // one entry per bin, in order
};

// The bin edges: the doubles nearest to from + i·width, computed in decimal from the shortest
// decimal spellings of `from` and `width` (so -1.0 and 0.05 give exactly the doubles nearest to
// -1.00, -0.95, …, 1.00, as numpy's linspace then round(5) does). The last edge is `to`.
Result<std::vector<double>> bin_edges(double from, double to, double width);

// Midpoints are (lo + hi) / 2 in doubles. An invalid parameter (shape <= 0, a non-finite value,
// too many bins) is an Error that says which.
Result<Bins> discretise(const Continuous& d, const BinSpec& spec);

}  // namespace ethos::num
