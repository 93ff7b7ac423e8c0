// Scenario files through the API: a scenario's timeline is the golden output `ethos test` checks
// (tests/golden), with its own character and with each of Table 1's.
#include <thread>

#include "ethos/scenarios.hpp"
#include "support.hpp"

namespace ethos::api_test {
namespace {

Scenarios load_scenarios(const std::filesystem::path& file, const ScenarioOptions& options = {}) {
    Loaded<Scenarios> loaded = Scenarios::load(file, options);
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    return std::move(*loaded.value);
}

}  // namespace

TEST_CASE("api: scenarios/case1.scenario runs to its golden timeline") {
    const Scenarios s = load_scenarios(source_dir() / "scenarios" / "case1.scenario");
    REQUIRE(s.has_governor());
    CHECK(s.scenarios() == std::vector<std::string>{"case1"});
    CHECK(s.tables().empty());
    CHECK(s.policy().name() == "facility_governor");
    CHECK(s.policy().characters() == std::vector<std::string>{"a", "ar", "arw", "wr"});

    Runner runner(s);
    const std::string golden = read_text(source_dir() / "tests" / "golden" / "scenarios" / "case1" / "case1.txt");
    CHECK(must(runner.timeline("case1")) == golden);
    // Again with the same runner: a run starts from the scenario, not from the last run.
    CHECK(must(runner.timeline("case1")) == golden);
    // With Table 1's characters: tests/golden/scenarios/table1/table1/case1-<character>.txt.
    for (const char* c : {"a", "ar", "arw", "wr"}) {
        INFO("character ", c);
        CHECK(must(runner.timeline("case1", c)) == read_text(source_dir() / "tests" / "golden" / "scenarios" / "table1" / "table1" / ("case1-" + std::string(c) + ".txt")));
    }
    CHECK(error_of(runner.timeline("case9")) == "there is no scenario `case9`");
    CHECK_FALSE(runner.timeline("case1", "nobody").ok());
}

TEST_CASE("api: the timeline's lines for case1 with arw") {
    const Scenarios s = load_scenarios(source_dir() / "scenarios" / "case1.scenario");
    Runner runner(s);
    const std::string text = must(runner.timeline("case1"));
    for (const char* line : {"scenario     case1\n", "governor     facility_governor\n",
                             "character    arw (wellbeing 4, autonomy 7, risk_propensity 5)\n",
                             "  10               FUP    none acceptable; FUP by fallback\n", "  26               REC    REC\n"})
        CHECK_MESSAGE(text.find(line) != std::string::npos, "missing: ", line);
}

TEST_CASE("api: two threads, each with its own Runner, share one Scenarios") {
    const Scenarios s = load_scenarios(source_dir() / "scenarios" / "case4.scenario");
    const std::string golden = read_text(source_dir() / "tests" / "golden" / "scenarios" / "case4" / "case4.txt");
    std::string got[2];
    {
        std::thread a([&] {
            Runner r(s);
            for (int i = 0; i < 3; ++i) {
                auto t = r.timeline("case4");
                got[0] = t ? t.value() : t.error().message;
            }
        });
        std::thread b([&] {
            Runner r(s);
            for (int i = 0; i < 3; ++i) {
                auto t = r.timeline("case4");
                got[1] = t ? t.value() : t.error().message;
            }
        });
        a.join();
        b.join();
    }
    CHECK(got[0] == golden);
    CHECK(got[1] == golden);
}

TEST_CASE("api: a scenario file that is missing is an E0200, and a world file loads idle only when allowed") {
    const Loaded<Scenarios> missing = Scenarios::load(source_dir() / "scenarios" / "no_such.scenario");
    REQUIRE_FALSE(missing.ok());
    REQUIRE(missing.problems.size() == 1);
    CHECK(missing.problems[0].code == "E0200");

    ScenarioOptions idle;
    idle.allow_idle = true;
    const Scenarios world = load_scenarios(source_dir() / "scenarios" / "medication_world.scenario", idle);
    CHECK_FALSE(world.has_governor());
}

}  // namespace ethos::api_test

namespace ethos::api_test {

TEST_CASE("api: the policy a scenario names decides as the same policy loaded on its own") {
    const Scenarios s = load_scenarios(source_dir() / "scenarios" / "case1.scenario");
    const Policy facility = load_policy(source_dir() / "policies" / "facility.policy");
    Decider by_scenario(s.policy()), by_file(facility);
    if (!need_medication_reference()) return;
    for (const Call& call : reference_calls()) {
        INFO("case", call.trace, " step ", call.step);
        Request a = must(read_request(s.policy(), call.request));
        Request b = must(read_request(facility, call.request));
        must_ok(by_scenario.decide(a.blackboard, a.candidates, a.character));
        must_ok(by_file.decide(b.blackboard, b.candidates, b.character));
        CHECK(to_json(by_scenario.decision()).dump() == to_json(by_file.decision()).dump());
    }
}

}  // namespace ethos::api_test
