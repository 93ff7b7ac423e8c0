// Bin edges in exact decimal arithmetic, and bin masses from Boost.Math CDFs. Boost is called with
// a policy that reports errors by returning NaN/inf instead of throwing; every value is checked
// here, and anything else Boost might throw is caught at this edge.
#include "engine/numerics/distribution.hpp"

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/constants/constants.hpp>
#include <boost/math/policies/policy.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <system_error>

namespace ethos::num {

namespace {

namespace bp = boost::math::policies;
// Only the error handling differs from Boost's default policy: the arithmetic (including
// promotion of double to long double inside the special functions) is the default one.
using Quiet = bp::policy<bp::domain_error<bp::ignore_error>, bp::pole_error<bp::ignore_error>,
                         bp::overflow_error<bp::ignore_error>, bp::underflow_error<bp::ignore_error>,
                         bp::denorm_error<bp::ignore_error>, bp::evaluation_error<bp::ignore_error>,
                         bp::rounding_error<bp::ignore_error>,
                         bp::indeterminate_result_error<bp::ignore_error>>;

constexpr std::size_t kMaxBins = 100000;
constexpr double kMaxShape = 1e6;

// The shortest spelling that reads back as x (std::to_chars without a format).
std::string shortest(double x) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

Error invalid(const std::string& what, double value, const std::string& requirement) {
    return Error{"discretise: " + what + " must be " + requirement + ", but it is " + shortest(value) + "."};
}

// A decimal number: (negative ? -1 : 1) × digits × 10^exp10, digits without leading zeros ("0" for 0).
struct Decimal {
    bool negative = false;
    std::string digits = "0";
    int exp10 = 0;
};

std::string strip_leading_zeros(std::string s) {
    const std::size_t first = s.find_first_not_of('0');
    if (first == std::string::npos) return "0";
    s.erase(0, first);
    return s;
}

// The shortest round-trip decimal of a finite x, parsed from std::to_chars ("-0.05", "1e+22", …).
Decimal shortest_decimal(double x) {
    const std::string text = shortest(x);
    Decimal d;
    std::size_t i = 0;
    if (i < text.size() && text[i] == '-') {
        d.negative = true;
        ++i;
    }
    std::string digits;
    int frac = 0;
    bool after_point = false;
    for (; i < text.size() && text[i] != 'e'; ++i) {
        if (text[i] == '.') {
            after_point = true;
            continue;
        }
        digits += text[i];
        if (after_point) ++frac;
    }
    int exponent = 0;
    if (i < text.size()) {  // 'e', then a sign and digits
        const char* begin = text.data() + i + 1;
        if (*begin == '+') ++begin;
        (void)std::from_chars(begin, text.data() + text.size(), exponent);
    }
    d.digits = strip_leading_zeros(digits);
    d.exp10 = exponent - frac;
    if (d.digits == "0") d.negative = false;
    return d;
}

int compare(const std::string& a, const std::string& b) {  // both without leading zeros
    if (a.size() != b.size()) return a.size() < b.size() ? -1 : 1;
    return a.compare(b) < 0 ? -1 : (a == b ? 0 : 1);
}

std::string add(const std::string& a, const std::string& b) {
    std::string out;
    int carry = 0;
    for (std::size_t i = 0; i < a.size() || i < b.size() || carry != 0; ++i) {
        int s = carry;
        if (i < a.size()) s += a[a.size() - 1 - i] - '0';
        if (i < b.size()) s += b[b.size() - 1 - i] - '0';
        out += static_cast<char>('0' + s % 10);
        carry = s / 10;
    }
    return strip_leading_zeros(std::string(out.rbegin(), out.rend()));
}

std::string subtract(const std::string& a, const std::string& b) {  // a >= b
    std::string out;
    int borrow = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        int s = (a[a.size() - 1 - i] - '0') - borrow;
        if (i < b.size()) s -= b[b.size() - 1 - i] - '0';
        borrow = s < 0 ? 1 : 0;
        out += static_cast<char>('0' + s + 10 * borrow);
    }
    return strip_leading_zeros(std::string(out.rbegin(), out.rend()));
}

// The double nearest to digits × 10^exp10 (correctly rounded by std::from_chars).
double to_double(const std::string& digits, int exp10) {
    const std::string text = digits + "e" + std::to_string(exp10);
    double value = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ec == std::errc::result_out_of_range)
        return static_cast<long>(digits.size()) + exp10 > 0 ? HUGE_VAL : 0.0;
    return value;
}

struct Model {
    const Continuous& d;

    double cdf(double x) const {
        switch (d.family) {
            case Family::gamma: {
                const double shape = d.p[0], scale = d.p[1], loc = d.p[2];
                if (!(x > loc)) return 0.0;
                const double y = (x - loc) / scale;
                if (std::isinf(y)) return 1.0;
                return boost::math::gamma_p(shape, y, Quiet());
            }
            case Family::normal: {
                const boost::math::normal_distribution<double, Quiet> n(d.p[0], d.p[1]);
                return boost::math::cdf(n, x);
            }
            case Family::beta: {
                const double y = (x - d.p[2]) / (d.p[3] - d.p[2]);
                if (!(y > 0.0)) return 0.0;
                if (!(y < 1.0)) return 1.0;
                return boost::math::ibeta(d.p[0], d.p[1], y, Quiet());
            }
        }
        return std::nan("");
    }

    double pdf(double x) const {
        switch (d.family) {
            case Family::gamma: {
                const double shape = d.p[0], scale = d.p[1], loc = d.p[2];
                const double y = (x - loc) / scale;
                if (y < 0.0 || std::isinf(y)) return 0.0;
                return boost::math::gamma_p_derivative(shape, y, Quiet()) / scale;
            }
            case Family::normal: {  // Boost's pdf squares x − mean before dividing, which overflows
                const double z = (x - d.p[0]) / d.p[1];
                return std::exp(-z * z / 2) / std::sqrt(2 * boost::math::constants::pi<double>()) / d.p[1];
            }
            case Family::beta: {
                const double width = d.p[3] - d.p[2];
                const double y = (x - d.p[2]) / width;
                if (y < 0.0 || y > 1.0) return 0.0;
                return boost::math::ibeta_derivative(d.p[0], d.p[1], y, Quiet()) / width;
            }
        }
        return std::nan("");
    }
};

std::string describe(const Continuous& d) {
    switch (d.family) {
        case Family::gamma:
            return "gamma(shape " + shortest(d.p[0]) + ", scale " + shortest(d.p[1]) + ", loc " + shortest(d.p[2]) + ")";
        case Family::normal: return "normal(mean " + shortest(d.p[0]) + ", sd " + shortest(d.p[1]) + ")";
        case Family::beta:
            return "beta(a " + shortest(d.p[0]) + ", b " + shortest(d.p[1]) + ", lo " + shortest(d.p[2]) + ", hi " +
                   shortest(d.p[3]) + ")";
    }
    return "the distribution";
}

std::optional<Error> validate(const Continuous& d) {
    const auto positive = [](const std::string& what, double v) -> std::optional<Error> {
        if (std::isfinite(v) && v > 0.0) return std::nullopt;
        return invalid(what, v, "a finite number greater than 0");
    };
    // Shape parameters are bounded: Boost's incomplete gamma and beta functions take minutes on
    // values such as 1e300, and a governor must not hang on a hostile policy.
    const auto shape = [](const std::string& what, double v) -> std::optional<Error> {
        if (std::isfinite(v) && v > 0.0 && v <= kMaxShape) return std::nullopt;
        return invalid(what, v, "a number greater than 0 and at most 1e6");
    };
    const auto finite = [](const std::string& what, double v) -> std::optional<Error> {
        if (std::isfinite(v)) return std::nullopt;
        return invalid(what, v, "a finite number");
    };
    switch (d.family) {
        case Family::gamma:
            if (auto e = shape("the gamma shape", d.p[0])) return e;
            if (auto e = positive("the gamma scale", d.p[1])) return e;
            return finite("the gamma loc", d.p[2]);
        case Family::normal:
            if (auto e = finite("the normal mean", d.p[0])) return e;
            return positive("the normal sd", d.p[1]);
        case Family::beta:
            if (auto e = shape("the beta a", d.p[0])) return e;
            if (auto e = shape("the beta b", d.p[1])) return e;
            if (auto e = finite("the beta lo", d.p[2])) return e;
            if (auto e = finite("the beta hi", d.p[3])) return e;
            if (!(d.p[3] - d.p[2] > 0.0) || !std::isfinite(d.p[3] - d.p[2]))
                return Error{"discretise: the beta hi (" + shortest(d.p[3]) + ") must be greater than its lo (" +
                             shortest(d.p[2]) + ")."};
            return std::nullopt;
    }
    return Error{"discretise: unknown distribution family."};
}

Result<Bins> discretise_unguarded(const Continuous& d, const BinSpec& spec) {
    if (auto e = validate(d)) return *e;
    auto edges = bin_edges(spec.from, spec.to, spec.width);
    if (!edges) return edges.error();
    const std::vector<double>& E = edges.value();
    const std::size_t n = E.size() - 1;
    const Model model{d};

    Bins bins;
    bins.lo.assign(E.begin(), E.end() - 1);
    bins.hi.assign(E.begin() + 1, E.end());
    bins.mid.resize(n);
    for (std::size_t i = 0; i < n; ++i) bins.mid[i] = (E[i] + E[i + 1]) / 2;

    bins.mass.resize(n);
    if (spec.by_mass) {
        std::vector<double> c(E.size());
        for (std::size_t i = 0; i < E.size(); ++i) {
            c[i] = model.cdf(E[i]);
            if (!(c[i] >= 0.0 && c[i] <= 1.0))
                return Error{"discretise: the cumulative distribution of " + describe(d) +
                             " could not be evaluated at " + shortest(E[i]) + " (Boost.Math gave " + shortest(c[i]) +
                             ")."};
        }
        for (std::size_t i = 0; i < n; ++i) bins.mass[i] = c[i + 1] - c[i];
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            const double p = model.pdf(bins.mid[i]);
            bins.mass[i] = p * spec.width;
            if (!(p >= 0.0) || !std::isfinite(bins.mass[i]))
                return Error{"discretise: the density of " + describe(d) + " could not be evaluated at " +
                             shortest(bins.mid[i]) + " (it gave " + shortest(p) + ")."};
        }
    }
    // All-zero masses would still pick a "most likely" bin (the first): a decision on nothing.
    if (std::all_of(bins.mass.begin(), bins.mass.end(), [](double m) { return m == 0.0; }))
        return Error{"discretise: " + describe(d) + " has no mass in [" + shortest(spec.from) + ", " + shortest(spec.to) + "]."};
    return bins;
}

}  // namespace

Result<std::vector<double>> bin_edges(double from, double to, double width) {
    if (!std::isfinite(from)) return invalid("the bin start `from`", from, "a finite number");
    if (!std::isfinite(to)) return invalid("the bin end `to`", to, "a finite number");
    if (!(std::isfinite(width) && width > 0.0))
        return invalid("the bin width", width, "a finite number greater than 0");
    if (!(from < to))
        return Error{"discretise: the bin start `from` (" + shortest(from) + ") must be less than the bin end `to` (" +
                     shortest(to) + ")."};
    const double count = (to - from) / width;
    if (!std::isfinite(count) || count > static_cast<double>(kMaxBins) + 0.5)
        return Error{"discretise: [" + shortest(from) + ", " + shortest(to) + "] in bins of width " + shortest(width) +
                     " would make more than " + std::to_string(kMaxBins) + " bins."};
    const double whole = std::nearbyint(count);
    if (whole < 1.0 || std::fabs(count - whole) > 1e-9)
        return Error{"discretise: the range [" + shortest(from) + ", " + shortest(to) +
                     "] is not a whole number of bins of width " + shortest(width) + " (it is " + shortest(count) +
                     " widths)."};
    const auto n = static_cast<std::size_t>(whole);

    // from + i·width in decimal: both scaled to the smaller exponent, then added as integers.
    const Decimal f = shortest_decimal(from), w = shortest_decimal(width);
    const int exp10 = std::min(f.exp10, w.exp10);
    const std::string f_digits = f.digits == "0" ? "0" : f.digits + std::string(static_cast<std::size_t>(f.exp10 - exp10), '0');
    const std::string w_digits = w.digits + std::string(static_cast<std::size_t>(w.exp10 - exp10), '0');

    std::vector<double> edges;
    edges.reserve(n + 1);
    std::string step = "0";  // i·width, in units of 10^exp10
    for (std::size_t i = 0; i < n; ++i, step = add(step, w_digits)) {
        if (!f.negative) {
            edges.push_back(to_double(add(f_digits, step), exp10));
        } else if (compare(f_digits, step) > 0) {
            edges.push_back(-to_double(subtract(f_digits, step), exp10));
        } else {
            edges.push_back(to_double(subtract(step, f_digits), exp10));  // 0 is +0.0
        }
    }
    edges.push_back(to);
    for (std::size_t i = 0; i < n; ++i)
        if (!(edges[i] < edges[i + 1]))
            return Error{"discretise: the bin width " + shortest(width) + " is too small for " + shortest(edges[i]) +
                         ": two bin edges are the same double."};
    return edges;
}

Result<Bins> discretise(const Continuous& d, const BinSpec& spec) {
    try {
        return discretise_unguarded(d, spec);
    } catch (const std::exception& e) {
        return Error{std::string("discretise: the distribution could not be evaluated (") + e.what() + ")."};
    } catch (...) {
        return Error{"discretise: the distribution could not be evaluated."};
    }
}

}  // namespace ethos::num
