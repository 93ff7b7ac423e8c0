// Private to the knowledge base: the numerics of fitting the encoders, step for step as the
// reference's numpy / scipy / scikit-learn compute them (SPEC §7.3 and Appendix A).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace ethos::kb::detail {

// numpy's pairwise summation of a contiguous float64 array (`np.add.reduce`): a plain loop below
// 8 elements, 8 accumulators up to 128, otherwise split at ⌊n/2⌋ rounded down to a multiple of 8.
double pairwise_sum(std::span<const double> a);

// The Yeo-Johnson transform of one value, as sklearn's PowerTransformer computes it.
double yeo_johnson(double x, double lambda);

// λ minimising the negative log-likelihood of the non-missing values (scipy 1.10 `bracket` on
// (−2, 2), then Brent). Empty if scipy would have raised (the bracket does not close).
std::optional<double> fit_yeo_johnson_lambda(std::span<const double> values);

struct Standardisation {
    double mean = 0.0, scale = 1.0;
};

// sklearn's StandardScaler fitted on YJ(column, λ): `column` is every case in file order with
// missing rows as NaN (nansum skips them in every sum; a 0.0 there would shift the centred sums)
// and `count` the number of non-missing rows.
Standardisation fit_standardisation(std::span<const double> transformed_column, std::size_t count);

}  // namespace ethos::kb::detail
