// Skipping a test case, as the test mains count it (tests/support/doctest_main.hpp): a case that
// calls skip() is reported as skipped (ctest's SKIP_RETURN_CODE 77 when every case run skipped);
// a case that neither asserts anything nor calls skip() fails. The reference implementation's
// data is the usual reason (tests/support/reference.hpp).
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace ethos::test {

// What the running test case said of itself; reset by the listener at each test case's start.
struct SkipState {
    bool skipped = false;
    std::string reason;
    static SkipState& current() {
        static SkipState state;
        return state;
    }
};

// Marks the running test case as skipped, saying why; the case should return right after.
inline void skip(std::string_view reason) {
    SkipState& s = SkipState::current();
    s.skipped = true;
    s.reason = std::string(reason);
    std::printf("skipped: %.*s\n", static_cast<int>(reason.size()), reason.data());
    std::fflush(stdout);
}

}  // namespace ethos::test
