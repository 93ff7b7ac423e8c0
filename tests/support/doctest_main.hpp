// doctest's main, with the suite's rules of what a pass is:
// - a test-case filter that matches nothing fails (ctest runs each test case by its name, and a
//   name CMake mangles, a `;` splitting it in two, would otherwise pass without running a check);
// - a test case that runs no assertion and does not call skip() fails: it proves nothing;
// - when every test case that ran called skip(), the exit status is 77, which ctest reports as
//   skipped (SKIP_RETURN_CODE), with the reason the case printed.
// Included by each suite's main.cpp; tests/support/selftest/ proves that each rule fires.
#pragma once

#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "tests/support/skip.hpp"

namespace ethos::test {

// What the run amounted to, for main below.
struct RunTally {
    unsigned matched = 0;               // test cases that passed the filters
    unsigned ran = 0;                   // test cases run to their end
    unsigned skipped = 0;               // of those, the ones that called skip()
    std::vector<std::string> vacuous;   // the ones that asserted nothing and did not skip
    static RunTally& current() {
        static RunTally tally;
        return tally;
    }
};

struct TallyListener : doctest::IReporter {
    explicit TallyListener(const doctest::ContextOptions&) {}
    std::string name;
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats& stats) override { RunTally::current().matched = stats.numTestCasesPassingFilters; }
    void test_case_start(const doctest::TestCaseData& data) override {
        name = data.m_name;
        SkipState::current() = SkipState{};
    }
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats& stats) override {
        // tests/codes/check_codes.py checks the codes emitted only after a run of every case.
        if (const char* log = std::getenv("ETHOS_CODE_LOG"); log != nullptr && *log != '\0')
            if (std::FILE* f = std::fopen(log, "a")) {
                std::fprintf(f, "ran:%s\n", name.c_str());
                std::fclose(f);
            }
        RunTally& t = RunTally::current();
        ++t.ran;
        if (SkipState::current().skipped) ++t.skipped;
        else if (stats.numAssertsCurrentTest == 0 && stats.testCaseSuccess) t.vacuous.push_back(name);
    }
    void test_case_exception(const doctest::TestCaseException&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_assert(const doctest::AssertData&) override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace ethos::test

DOCTEST_REGISTER_LISTENER("ethos_tally", 1, ethos::test::TallyListener);

int main(int argc, char** argv) {
    doctest::Context context(argc, argv);
    const int failures = context.run();
    if (context.shouldExit()) return failures;
    const ethos::test::RunTally& tally = ethos::test::RunTally::current();
    bool filtered = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        filtered = filtered || arg.starts_with("--test-case=") || arg.starts_with("-tc=");
    }
    if (filtered && tally.matched == 0) {
        std::fprintf(stderr, "doctest: no test case matches the filter: nothing was run\n");
        return 1;
    }
    for (const std::string& name : tally.vacuous)
        std::fprintf(stderr, "doctest: test case \"%s\" ran no assertion and did not call skip(): it proves nothing\n", name.c_str());
    if (!tally.vacuous.empty()) return 1;
    if (failures == 0 && tally.ran > 0 && tally.skipped == tally.ran) return 77;
    return failures;
}
