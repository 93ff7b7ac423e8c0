// Decimal rounding. Every mode except `half_even_scaled` is decided on the exact decimal expansion
// of the binary double (which is always finite: x = m·2^e = m·5^-e / 10^-e), then the rounded
// decimal is converted back with one correctly rounded std::from_chars, as CPython's round() does
// with _Py_dg_dtoa(mode 3) + _Py_dg_strtod. `half_even_scaled` is numpy's PyArray_Round, including
// numpy's own power_of_ten (repeated multiplication above 1e8).
#include "engine/numerics/rounding.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace ethos::num {

namespace {

constexpr std::uint32_t kLimbBase = 1'000'000'000;  // limbs hold 9 decimal digits each

// value *= factor, for a little-endian base-1e9 number; factor * 1e9 must fit in 64 bits.
void multiply(std::vector<std::uint32_t>& limbs, std::uint32_t factor) {
    std::uint64_t carry = 0;
    for (auto& limb : limbs) {
        const std::uint64_t t = std::uint64_t{limb} * factor + carry;
        limb = static_cast<std::uint32_t>(t % kLimbBase);
        carry = t / kLimbBase;
    }
    while (carry != 0) {
        limbs.push_back(static_cast<std::uint32_t>(carry % kLimbBase));
        carry /= kLimbBase;
    }
}

// The exact decimal expansion of a finite, nonzero |x|: |x| = digits × 10^-frac, with `digits`
// free of leading zeros and frac >= 0.
struct ExactDecimal {
    std::string digits;
    int frac = 0;
};

ExactDecimal exact_decimal(double x) {
    int e = 0;
    const double f = std::frexp(std::fabs(x), &e);  // |x| = f·2^e, f in [0.5, 1)
    auto m = static_cast<std::uint64_t>(std::ldexp(f, 53));  // exact: f has at most 53 bits
    e -= 53;
    while ((m & 1U) == 0) {
        m >>= 1;
        ++e;
    }
    std::vector<std::uint32_t> limbs;
    for (std::uint64_t t = m; t != 0; t /= kLimbBase)
        limbs.push_back(static_cast<std::uint32_t>(t % kLimbBase));

    ExactDecimal out;
    if (e >= 0) {  // an integer: m·2^e
        for (int left = e; left > 0; left -= 29) multiply(limbs, std::uint32_t{1} << std::min(left, 29));
    } else {  // m·2^e = m·5^-e / 10^-e
        constexpr std::uint32_t kFive12 = 244'140'625;  // 5^12
        int left = -e;
        for (; left >= 12; left -= 12) multiply(limbs, kFive12);
        std::uint32_t rest = 1;
        for (; left > 0; --left) rest *= 5;
        multiply(limbs, rest);
        out.frac = -e;
    }
    out.digits = std::to_string(limbs.back());
    for (std::size_t i = limbs.size() - 1; i-- > 0;) {
        std::string part = std::to_string(limbs[i]);
        out.digits.append(9 - part.size(), '0');
        out.digits += part;
    }
    return out;
}

// The double nearest to digits × 10^exp10 (digits: a nonempty decimal integer), ±inf on overflow.
double decimal_to_double(const std::string& digits, int exp10) {
    std::string text = digits;
    text += 'e';
    text += std::to_string(exp10);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    (void)ptr;
    if (ec == std::errc::result_out_of_range) {
        // from_chars leaves `value` alone when the result over- or underflows.
        const std::size_t first = digits.find_first_not_of('0');
        if (first == std::string::npos) return 0.0;
        const auto magnitude = static_cast<long>(digits.size() - first) + exp10;  // 10^(magnitude-1) <= v
        return magnitude > 0 ? HUGE_VAL : 0.0;
    }
    return value;
}

// digits + 1, as decimal strings.
void increment(std::string& digits) {
    for (std::size_t i = digits.size(); i-- > 0;) {
        if (digits[i] != '9') {
            ++digits[i];
            return;
        }
        digits[i] = '0';
    }
    digits.insert(digits.begin(), '1');
}

// numpy's power_of_ten (numpy/core/src/multiarray/calculation.c), bit for bit.
double numpy_power_of_ten(int n) {
    static constexpr std::array<double, 9> p10 = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
    if (n < 9) return p10[static_cast<std::size_t>(n)];
    double ret = 1e9;
    while (n-- > 9) ret *= 10.;
    return ret;
}

// numpy's np.round(x, digits) for a float64. Where numpy's 10^|digits| overflows (|digits| > 308)
// numpy returns NaN; we return the exact-value answer instead (x itself, or ±0).
double numpy_round(double x, int digits) {
    if (digits >= 0) {
        const double f = digits > 400 ? HUGE_VAL : numpy_power_of_ten(digits);
        if (std::isinf(f)) return x;
        return std::rint(x * f) / f;
    }
    const double f = digits < -400 ? HUGE_VAL : numpy_power_of_ten(-digits);
    if (std::isinf(f)) return 0.0 * x;
    return std::rint(x / f) * f;
}

}  // namespace

std::span<const RoundingName> rounding_names() {
    static constexpr RoundingName names[] = {
        {"half_even", Rounding::half_even},
        {"half_even_scaled", Rounding::half_even_scaled},
        {"half_up", Rounding::half_up},
        {"half_away", Rounding::half_away},
        {"toward_zero", Rounding::toward_zero},
        {"floor", Rounding::floor},
        {"ceil", Rounding::ceil},
    };
    return names;
}

std::optional<Rounding> rounding_from_name(std::string_view name) {
    for (const auto& [n, r] : rounding_names())
        if (n == name) return r;
    return std::nullopt;
}

namespace {

// Whether the magnitude keeps the integer it is truncated to (false) or moves away from zero.
bool away_from_zero(Rounding mode, bool exact, bool tie, bool above, bool odd, bool negative) {
    switch (mode) {
        case Rounding::half_even: return above || (tie && odd);
        case Rounding::half_up: return above || (tie && !negative);
        case Rounding::half_away: return above || tie;
        case Rounding::toward_zero: return false;
        case Rounding::floor: return negative && !exact;
        case Rounding::ceil: return !negative && !exact;
        case Rounding::half_even_scaled: break;  // numpy_round
    }
    return false;
}

// The same decision as on the exact decimal expansion, made in doubles where that is exact:
// 0 <= digits <= 22 (10^digits is a double), |x|·10^digits below 2^52 and far from underflow.
// |x|·10^d = p + e exactly (an fma gives the product's rounding error e); the integer part and
// the comparison of the fraction with 0 and ½ then follow from exact differences of doubles. The
// result, k / 10^d, is the double nearest to the decimal k·10^-d, as from_chars would give.
std::optional<double> round_in_doubles(double x, int digits, Rounding mode) {
    if (digits < 0 || digits > 22 || std::fabs(x) < 0x1p-900) return std::nullopt;
    static constexpr double powers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const double f = powers[digits];
    const bool negative = std::signbit(x);
    const double a = std::fabs(x);
    const double p = a * f;
    if (!(p < 0x1p52)) return std::nullopt;
    const double e = std::fma(a, f, -p);   // a·f = p + e
    const double r = std::rint(p);
    const double d = p - r;                // exact: |d| <= ½ and r is within a factor 2 of p (or 0)
    // t = d + e = a·f − r, in (−1, 1): below 0 the integer part is r − 1.
    const bool nonnegative = d > -e || d == -e;
    double whole = r;
    bool exact = false, tie = false, above = false;
    if (nonnegative) {
        exact = d == -e;
        if (d >= 0.25) {                   // d − ½ is exact here; below, t < ½ as |e| <= ¼
            tie = d - 0.5 == -e;
            above = d - 0.5 > -e;
        }
    } else {
        whole = r - 1;                     // the fraction is 1 + t, above ½ unless t <= −½
        if (d <= -0.25) {
            tie = d + 0.5 == -e;
            above = d + 0.5 > -e;
        } else {
            above = true;
        }
    }
    const bool odd = std::fmod(whole, 2.0) != 0;
    if (away_from_zero(mode, exact, tie, above, odd, negative)) whole += 1;
    const double magnitude = whole / f;
    return negative ? -magnitude : magnitude;
}

}  // namespace

double round_to(double x, int digits, Rounding mode) {
    if (!std::isfinite(x)) return x;
    if (mode == Rounding::half_even_scaled) return numpy_round(x, digits);
    if (x == 0.0) return x;
    if (const auto fast = round_in_doubles(x, digits, mode)) return *fast;
    return round_exactly(x, digits, mode);
}

double round_exactly(double x, int digits, Rounding mode) {
    if (!std::isfinite(x)) return x;
    if (mode == Rounding::half_even_scaled) return numpy_round(x, digits);
    if (x == 0.0) return x;
    // A double has at most 1074 fractional decimal digits, but rounding at more than 323 places
    // moves it by less than a quarter of the smallest subnormal, so it comes back unchanged
    // (CPython's NDIGITS_MAX). Below -330 every mode gives ±0 or overflows, as at -330.
    if (digits > 323) return x;
    if (digits < -330) digits = -330;

    ExactDecimal d = exact_decimal(x);
    if (d.frac <= digits) return x;  // already exact at this many places
    const auto drop = static_cast<std::size_t>(d.frac - digits);
    if (d.digits.size() <= drop) d.digits.insert(0, drop + 1 - d.digits.size(), '0');
    std::string kept = d.digits.substr(0, d.digits.size() - drop);
    const std::string_view tail = std::string_view(d.digits).substr(d.digits.size() - drop);

    // Compare the dropped tail with half a unit of the last kept place.
    const bool rest_zero = tail.find_first_not_of('0', 1) == std::string_view::npos;
    const bool exact = tail[0] == '0' && rest_zero;
    const bool tie = tail[0] == '5' && rest_zero;
    const bool above = tail[0] > '5' || (tail[0] == '5' && !rest_zero);
    const bool negative = std::signbit(x);
    const bool odd = ((kept.back() - '0') % 2) != 0;

    if (away_from_zero(mode, exact, tie, above, odd, negative)) increment(kept);
    const double magnitude = decimal_to_double(kept, -digits);
    return negative ? -magnitude : magnitude;
}

}  // namespace ethos::num
