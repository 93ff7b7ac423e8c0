// A unified diff of two texts, line by line (for golden files that no longer match), and what
// changed in a table against an earlier one (`ethos table --baseline`).
#pragma once

#include <string>

#include "engine/scenario/table.hpp"

namespace ethos::cli {

// `ethos table --baseline FILE`'s report: the columns and rows added or removed, the policy when
// it is another, and each changed cell of both, one a line; "no cell changed against FILE" when
// nothing did.
std::string table_changes_text(const scenario::TableChanges& changes, const std::string& baseline);

// Empty when the texts are equal. Hunks carry three lines of context, as `diff -u`.
std::string unified_diff(const std::string& expected, const std::string& actual, const std::string& expected_name,
                         const std::string& actual_name);

}  // namespace ethos::cli
