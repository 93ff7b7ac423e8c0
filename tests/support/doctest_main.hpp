// doctest's main, failing when the test-case filter matches nothing. ctest runs each test case by
// its name (doctest_discover_tests), and a name CMake mangles (a `;` splits it in two) would match
// no test case and pass without running a single check. Included by each suite's main.cpp.
#pragma once

#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <string_view>

namespace ethos::test {

// Counts the test cases that pass the filters, for main below.
struct FilterMatches : doctest::IReporter {
    explicit FilterMatches(const doctest::ContextOptions&) {}
    static unsigned& count() {
        static unsigned n = 0;
        return n;
    }
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats& stats) override { count() = stats.numTestCasesPassingFilters; }
    void test_case_start(const doctest::TestCaseData&) override {}
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats&) override {}
    void test_case_exception(const doctest::TestCaseException&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_assert(const doctest::AssertData&) override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace ethos::test

DOCTEST_REGISTER_LISTENER("filter_matches", 1, ethos::test::FilterMatches);

int main(int argc, char** argv) {
    doctest::Context context(argc, argv);
    const int failures = context.run();
    if (context.shouldExit()) return failures;
    bool filtered = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        filtered = filtered || arg.starts_with("--test-case=") || arg.starts_with("-tc=");
    }
    if (filtered && ethos::test::FilterMatches::count() == 0) {
        std::fprintf(stderr, "doctest: no test case matches the filter: nothing was run\n");
        return 1;
    }
    return failures;
}
