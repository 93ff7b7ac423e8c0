// Test cases that exercise the rules of the suite's main (tests/support/doctest_main.hpp): each
// is run alone by a ctest test (tests/CMakeLists.txt) that checks its exit status and message.
#include "tests/support/doctest_main.hpp"

TEST_CASE("selftest: a case that asserts passes") { CHECK(1 + 1 == 2); }

TEST_CASE("selftest: a case that asserts nothing") {
    int n = 0;
    for (int i = 0; i < n; ++i) CHECK(i >= 0);   // a loop over nothing checks nothing
}

TEST_CASE("selftest: a case that skips") {
    ethos::test::skip("the planted reason");
}

TEST_CASE("selftest: a case that fails") { CHECK(1 + 1 == 3); }
