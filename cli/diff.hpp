// A unified diff of two texts, line by line (for golden files that no longer match).
#pragma once

#include <string>

namespace ethos::cli {

// Empty when the texts are equal. Hunks carry three lines of context, as `diff -u`.
std::string unified_diff(const std::string& expected, const std::string& actual, const std::string& expected_name,
                         const std::string& actual_name);

}  // namespace ethos::cli
