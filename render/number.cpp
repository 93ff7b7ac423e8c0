#include "render/number.hpp"

#include <cmath>
#include <fmt/format.h>

namespace ethos::render {

std::string human_number(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (x == 0.0) return "0";
    std::string s = fmt::format("{:.6g}", x);
    if (s == "-0") return "0";
    return s;
}

}  // namespace ethos::render
