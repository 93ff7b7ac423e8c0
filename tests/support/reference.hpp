// Where the reference implementation's data is: the folder named by $ETHOS_REFERENCE, else
// ../shared/reference beside the source tree (the developers' copy; it is not part of the
// project). Read at run time, so that one build's suite can run with and without it; a test that
// needs it skips without it (tests/support/skip.hpp), and tests/needs-reference.txt lists them.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/skip.hpp"

namespace ethos::test {

inline std::filesystem::path reference_root() {
    if (const char* named = std::getenv("ETHOS_REFERENCE"); named != nullptr && *named != '\0') return named;
    return std::filesystem::path(ETHOS_SOURCE_DIR) / ".." / "shared" / "reference";
}

// The medication dilemma's folder: SPEC.md, case_base.json and traces/.
inline std::filesystem::path medication_reference() { return reference_root() / "medication"; }
inline std::filesystem::path medication_case_base() { return medication_reference() / "case_base.json"; }
inline std::filesystem::path medication_traces() { return medication_reference() / "traces"; }

// The reference policy (not shipped: it reproduces the reference, quirks included), loaded with
// the reference's own case base from medication_case_base().
inline std::filesystem::path reference_policy_file() {
    return std::filesystem::path(ETHOS_SOURCE_DIR) / "tests" / "reference" / "reference.policy";
}

inline bool have_medication_reference() {
    std::error_code ec;
    return std::filesystem::is_regular_file(medication_case_base(), ec) &&
           std::filesystem::is_regular_file(medication_traces() / "case1.json", ec);
}

// Skips the running test case when the reference is not here; true when it is. Use as
// `if (!need_medication_reference()) return;`.
inline bool need_medication_reference() {
    if (have_medication_reference()) return true;
    skip("needs the reference implementation's medication data in " + medication_reference().string() +
         " (set ETHOS_REFERENCE to the folder that holds medication/)");
    return false;
}

}  // namespace ethos::test
