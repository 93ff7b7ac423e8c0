// Numbers in text a person reads (explanations, runs, tuning reasons). JSON keeps every digit.
#pragma once

#include <string>

namespace ethos::render {

// Six significant digits, trailing zeros dropped, an exponent outside [1e-4, 1e6) ("0.00413",
// "1.33333", "10", "2.5e-07"), -0 as 0; "nan", "inf", "-inf".
std::string human_number(double x);

}  // namespace ethos::render
