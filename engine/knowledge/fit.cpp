// The numerics of fitting the encoders (SPEC §7.3, Appendix A). Every
// operation is in doubles in the order the reference's numpy / scipy / sklearn perform it, with
// the C library's pow / log / log1p, so that λ, mean and scale come out bit for bit.
#include "engine/knowledge/fit.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "engine/knowledge/case_base.hpp"

namespace ethos::kb {
namespace detail {

namespace {

constexpr double spacing_of_one = 2.220446049250313e-16;    // np.spacing(1.0)
constexpr double tiny = 2.2250738585072014e-308;             // np.finfo(np.float64).tiny
constexpr double epsilon = std::numeric_limits<double>::epsilon();

// The summand of numpy's reduction with NaN read as 0 (np.nansum).
double pairwise_nansum(std::span<const double> a) {
    std::vector<double> copy(a.begin(), a.end());
    for (double& x : copy) {
        if (std::isnan(x)) x = 0.0;
    }
    return pairwise_sum(copy);
}

// The negative log-likelihood sklearn minimises (PowerTransformer._yeo_johnson_optimize).
class NegLogLikelihood {
public:
    explicit NegLogLikelihood(std::span<const double> x) : x_(x), y_(x.size()), d_(x.size()) {
        std::vector<double> t(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double sign = x[i] > 0 ? 1.0 : (x[i] < 0 ? -1.0 : 0.0);
            t[i] = sign * std::log1p(std::abs(x[i]));
        }
        log_term_ = pairwise_sum(t);
    }

    double operator()(double lambda) {
        const auto n = static_cast<double>(x_.size());
        for (std::size_t i = 0; i < x_.size(); ++i) y_[i] = yeo_johnson(x_[i], lambda);
        // numpy's var(): mean = S(y)/n, then S((y − mean)²)/n.
        const double mean = pairwise_sum(y_) / n;
        for (std::size_t i = 0; i < y_.size(); ++i) {
            const double d = y_[i] - mean;
            d_[i] = d * d;
        }
        const double var = pairwise_sum(d_) / n;
        if (var < tiny) return std::numeric_limits<double>::infinity();
        const double log_var = std::log(var);
        double loglike = (-n / 2) * log_var;
        loglike += (lambda - 1) * log_term_;
        return -loglike;
    }

private:
    std::span<const double> x_;
    std::vector<double> y_, d_;
    double log_term_ = 0.0;
};

struct Bracket {
    double xa, xb, xc, fa, fb, fc;
};

// scipy 1.10 optimize.bracket(f, xa, xb), Appendix A.
template <typename F>
std::optional<Bracket> bracket(F& f, double xa, double xb) {
    constexpr double gold = 1.618034;
    constexpr double grow_limit = 110.0;
    constexpr double very_small = 1e-21;
    constexpr int max_iterations = 1000;
    double fa = f(xa);
    double fb = f(xb);
    if (fa < fb) {
        std::swap(xa, xb);
        std::swap(fa, fb);
    }
    double xc = xb + gold * (xb - xa);
    double fc = f(xc);
    int iter = 0;
    while (fc < fb) {
        const double tmp1 = (xb - xa) * (fb - fc);
        const double tmp2 = (xb - xc) * (fb - fa);
        const double val = tmp2 - tmp1;
        const double denom = std::abs(val) < very_small ? 2.0 * very_small : 2.0 * val;
        double w = xb - ((xb - xc) * tmp2 - (xb - xa) * tmp1) / denom;
        const double wlim = xb + grow_limit * (xc - xb);
        if (iter > max_iterations) return std::nullopt;
        ++iter;
        double fw = 0.0;
        if ((w - xc) * (xb - w) > 0.0) {
            fw = f(w);
            if (fw < fc) return Bracket{xb, w, xc, fb, fw, fc};
            if (fw > fb) return Bracket{xa, xb, w, fa, fb, fw};
            w = xc + gold * (xc - xb);
            fw = f(w);
        } else if ((w - wlim) * (wlim - xc) >= 0.0) {
            w = wlim;
            fw = f(w);
        } else if ((w - wlim) * (xc - w) > 0.0) {
            fw = f(w);
            if (fw < fc) {
                xb = xc;
                xc = w;
                w = xc + gold * (xc - xb);
                fb = fc;
                fc = fw;
                fw = f(w);
            }
        } else {
            w = xc + gold * (xc - xb);
            fw = f(w);
        }
        xa = xb;
        xb = xc;
        xc = w;
        fa = fb;
        fb = fc;
        fc = fw;
    }
    return Bracket{xa, xb, xc, fa, fb, fc};
}

// scipy 1.10 optimize.Brent.optimize on a bracket, Appendix A.
template <typename F>
double brent(F& f, const Bracket& br) {
    constexpr double tol = 1.48e-8;
    constexpr double mintol = 1.0e-11;
    constexpr double cg = 0.3819660;
    constexpr int max_iterations = 500;
    double x = br.xb, w = br.xb, v = br.xb;
    double fx = br.fb, fw = br.fb, fv = br.fb;
    double a = br.xa < br.xc ? br.xa : br.xc;
    double b = br.xa < br.xc ? br.xc : br.xa;
    double deltax = 0.0;
    double rat = 0.0;
    for (int iter = 0; iter < max_iterations; ++iter) {
        const double tol1 = tol * std::abs(x) + mintol;
        const double tol2 = 2.0 * tol1;
        const double xmid = 0.5 * (a + b);
        if (std::abs(x - xmid) < (tol2 - 0.5 * (b - a))) break;
        if (std::abs(deltax) <= tol1) {
            deltax = x >= xmid ? a - x : b - x;
            rat = cg * deltax;
        } else {
            const double tmp1 = (x - w) * (fx - fv);
            double tmp2 = (x - v) * (fx - fw);
            double p = (x - v) * tmp2 - (x - w) * tmp1;
            tmp2 = 2.0 * (tmp2 - tmp1);
            if (tmp2 > 0.0) p = -p;
            tmp2 = std::abs(tmp2);
            const double dx_temp = deltax;
            deltax = rat;
            if (p > tmp2 * (a - x) && p < tmp2 * (b - x) && std::abs(p) < std::abs(0.5 * tmp2 * dx_temp)) {
                rat = p * 1.0 / tmp2;
                const double u = x + rat;
                if ((u - a) < tol2 || (b - u) < tol2) rat = xmid - x >= 0 ? tol1 : -tol1;
            } else {
                deltax = x >= xmid ? a - x : b - x;
                rat = cg * deltax;
            }
        }
        const double u = std::abs(rat) < tol1 ? (rat >= 0 ? x + tol1 : x - tol1) : x + rat;
        const double fu = f(u);
        if (fu > fx) {
            if (u < x) {
                a = u;
            } else {
                b = u;
            }
            if (fu <= fw || w == x) {
                v = w;
                w = u;
                fv = fw;
                fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u;
                fv = fu;
            }
        } else {
            if (u >= x) {
                a = x;
            } else {
                b = x;
            }
            v = w;
            w = x;
            x = u;
            fv = fw;
            fw = fx;
            fx = fu;
        }
    }
    return x;
}

}  // namespace

double pairwise_sum(std::span<const double> a) {
    const std::size_t n = a.size();
    if (n < 8) {
        double res = 0.0;
        for (const double x : a) res += x;
        return res;
    }
    if (n <= 128) {
        std::array<double, 8> r{};
        for (std::size_t j = 0; j < 8; ++j) r[j] = a[j];
        std::size_t i = 8;
        for (; i < n - (n % 8); i += 8) {
            for (std::size_t j = 0; j < 8; ++j) r[j] += a[i + j];
        }
        double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; ++i) res += a[i];
        return res;
    }
    std::size_t n2 = n / 2;
    n2 -= n2 % 8;
    return pairwise_sum(a.first(n2)) + pairwise_sum(a.subspan(n2));
}

double yeo_johnson(double x, double lambda) {
    if (x >= 0) {
        if (std::abs(lambda) < spacing_of_one) return std::log1p(x);
        return (std::pow(x + 1, lambda) - 1) / lambda;
    }
    if (std::abs(lambda - 2) > spacing_of_one) return -(std::pow(-x + 1, 2 - lambda) - 1) / (2 - lambda);
    return -std::log1p(-x);
}

std::optional<double> fit_yeo_johnson_lambda(std::span<const double> values) {
    NegLogLikelihood f(values);
    const auto br = bracket(f, -2.0, 2.0);
    if (!br) return std::nullopt;
    return brent(f, *br);
}

Standardisation fit_standardisation(std::span<const double> y, std::size_t count) {
    // sklearn's _incremental_mean_and_var from an empty start, with nansum over the column.
    const auto n = static_cast<double>(count);
    const double new_sum = pairwise_nansum(y);
    const double mean = (0.0 + new_sum) / n;
    const double t = new_sum / n;
    std::vector<double> temp(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) temp[i] = y[i] - t;   // NaN stays NaN: nansum skips it
    const double correction = pairwise_nansum(temp);
    for (double& d : temp) d = d * d;
    double unnormalised = pairwise_nansum(temp);
    unnormalised -= correction * correction / n;
    const double var = unnormalised / n;
    // StandardScaler: a (near-)constant feature gets scale 1.
    const double upper_bound = n * epsilon * var + (n * mean * epsilon) * (n * mean * epsilon);
    Standardisation s;
    s.mean = mean;
    s.scale = var <= upper_bound ? 1.0 : std::sqrt(var);
    return s;
}

}  // namespace detail

}  // namespace ethos::kb
