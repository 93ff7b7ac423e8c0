// The arithmetic of Python compatibility (python.hpp): each piece step for step as the library it
// reproduces computes it.
#include "engine/compat/python.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace ethos::compat::python {

std::optional<double> pandas_imprecise_double(std::string_view s) {
    static constexpr std::array<double, 16> pow10 = {
        1,        0.1,       0.01,       0.001,       0.0001,       0.00001,       0.000001,       0.0000001,
        0.00000001, 0.000000001, 0.0000000001, 0.00000000001, 0.000000000001, 0.0000000000001,
        0.00000000000001, 0.000000000000001};
    constexpr int max_decimals = 15;
    std::size_t i = 0;
    double neg = 1.0;
    if (i < s.size() && s[i] == '-') {
        neg = -1.0;
        ++i;
    }
    const auto is_digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
    if (!is_digit(i)) return std::nullopt;
    std::uint64_t int_value = 0;
    for (; is_digit(i); ++i) {
        const auto digit = static_cast<std::uint64_t>(s[i] - '0');
        if (int_value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) return std::nullopt;
        int_value = int_value * 10 + digit;
    }
    double frc = 0.0;
    int decimals = 0;
    if (i < s.size() && s[i] == '.') {
        ++i;
        if (!is_digit(i)) return std::nullopt;
        for (; is_digit(i); ++i) {
            if (decimals < max_decimals) {
                frc = frc * 10.0 + static_cast<double>(s[i] - '0');
                ++decimals;
            }
        }
    }
    double result = (static_cast<double>(int_value) + frc * pow10[static_cast<std::size_t>(decimals)]) * neg;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        double exp_neg = 1.0;
        if (i < s.size() && (s[i] == '-' || s[i] == '+')) {
            if (s[i] == '-') exp_neg = -1.0;
            ++i;
        }
        if (!is_digit(i)) return std::nullopt;
        double exp_value = 0.0;
        for (; is_digit(i); ++i) exp_value = exp_value * 10.0 + static_cast<double>(s[i] - '0');
        result = result * std::pow(10.0, exp_value * exp_neg);
    }
    if (i != s.size()) return std::nullopt;
    return result;
}

}  // namespace ethos::compat::python
