// Budgets and size limits at run time (issue 15, class 3; docs/reliability.md): a candidate's
// rating and a scenario step each have an operation budget, strings a size, and a step a number
// of notes, messages and proposals. Each is tested on both sides of its limit, through the CLI.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "engine/graph/evaluator.hpp"
#include "engine/scenario/interpreter.hpp"
#include "golden.hpp"
#include "support/loaded_run.hpp"

namespace ethos::test {
namespace {

std::filesystem::path run_dir() { return source_dir() / "tests" / "run"; }

// The first line of the output that says `error:`, or "" when there is none.
std::string error_line(const Run& run) {
    std::size_t at = 0;
    while (at < run.output.size()) {
        const std::size_t end = run.output.find('\n', at);
        const std::string line = run.output.substr(at, end == std::string::npos ? std::string::npos : end - at);
        if (line.find(": error[") != std::string::npos) return line;
        if (end == std::string::npos) break;
        at = end + 1;
    }
    return "";
}

}  // namespace

TEST_CASE("budgets: a string may grow to 1 MiB and no further") {
    static_assert(graph::Evaluator::max_string_bytes == 1u << 20);
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario doubling --steps 19 --format json");
    REQUIRE(at.exit_code == 0);
    const auto trace = nlohmann::json::parse(at.output.substr(at.output.find('{')));
    CHECK(trace["final_state"]["robot"]["t"].get<std::string>().size() == graph::Evaluator::max_string_bytes);
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario doubling --steps 20");
    CHECK(over.exit_code == 2);
    CHECK(error_line(over) ==
          "budgets_world.scenario:17:13: error[E0930]: the run stopped at step 20: a string of 2097152 bytes; the limit is 1048576 bytes (1 MiB)");
}

TEST_CASE("budgets: a step may write 10000 notes, and not one more") {
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario notes");
    CHECK(at.exit_code == 0);
    CHECK(error_line(at) == "");
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario notes --set extra=true");
    CHECK(over.exit_code == 2);
    // (stderr's line may follow a note that stdout has begun)
    CHECK(over.output.find("budgets_world.scenario:26:11: error[E0930]: the run stopped at step 1: more than 10000 notes written in one step\n") !=
          std::string::npos);
}

TEST_CASE("budgets: a mailbox may hold 10000 unread messages, and not one more") {
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario unread --steps 2");
    CHECK(at.exit_code == 0);
    CHECK(error_line(at) == "");
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario unread --steps 3");
    CHECK(over.exit_code == 2);
    CHECK(over.output.find("budgets_world.scenario:58:15: error[E0930]: the run stopped at step 3: the mailbox of `listener` already holds "
                           "10000 unread messages, the limit\n") != std::string::npos);
}

TEST_CASE("budgets: a run may keep 64 MiB of notes and messages, and not one byte more") {
    // Nineteen steps double a string to 1 MiB; the twentieth notes it 64 times.
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario kept --steps 20 --format json");
    REQUIRE(at.exit_code == 0);
    const auto trace = nlohmann::json::parse(at.output.substr(at.output.find('{')));
    REQUIRE(trace["records"].size() == 64);
    CHECK(trace["records"][63].get<std::string>().size() == std::size_t{1} << 20);
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario kept --steps 20 --set extra=true");
    CHECK(over.exit_code == 2);
    CHECK(over.output.find("budgets_world.scenario:77:13: error[E0930]: the run stopped at step 20: the notes and messages of the run would "
                           "pass 64 MiB, the limit\n") != std::string::npos);
}

TEST_CASE("budgets: a decision may have 10000 candidates proposed, and not one more") {
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario proposals --format json");
    REQUIRE(at.exit_code == 0);
    const auto trace = nlohmann::json::parse(at.output.substr(at.output.find('{')));
    CHECK(trace["decisions"][0]["candidates"].size() == 10000);
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario proposals --set extra=true");
    CHECK(over.exit_code == 2);
    CHECK(error_line(over) == "budgets_world.scenario:46:19: error[E0930]: the run stopped at step 1: more than 10000 behaviours proposed for one decision");
}

TEST_CASE("budgets: a step of 10^4 iterations runs, and one of 10^8 stops at the budget of 10^7 operations") {
    static_assert(graph::Evaluator::max_operations == 10'000'000);
    const Run at = run_ethos(run_dir(), "run budgets_world.scenario --scenario notes");   // 10^4 iterations, 10^4 notes
    CHECK(at.exit_code == 0);
    const Run over = run_ethos(run_dir(), "run budgets_world.scenario --scenario loops");
    CHECK(over.exit_code == 2);
    CHECK(error_line(over) ==
          "budgets_world.scenario:33:25: error[E0930]: the run stopped at step 1: the step needs more than its budget of 10000000 operations");
}

TEST_CASE("budgets: a candidate whose rating spends without end fails alone, and the rules decide and say why") {
    const std::filesystem::path dir = source_dir() / "tests" / "decide";
    const Run light = run_ethos(dir, "decide ../governor/budget.policy --input stranger_at_night.json --format json");
    CHECK(light.exit_code == 2);   // stranger_at_night.json has no `heavy`: the policy is door's plus one input
    CHECK(error_line(light) == "stranger_at_night.json: error[E0910]: blackboard: missing input `heavy`");
    const Run heavy = run_ethos(dir, "decide ../governor/budget.policy --input budget_heavy.json --format json");
    REQUIRE(heavy.exit_code == 0);
    const auto d = nlohmann::json::parse(heavy.output);
    REQUIRE(d["candidates"].size() == 2);
    for (const auto& c : d["candidates"]) {
        const std::string explanation = c["explanation"];
        CHECK(explanation.find("The evaluator `psrb` was not applied: the utility of `safety`: the candidate's rating needs more than its budget of "
                               "10000000 operations (at ../governor/budget.policy:58:70)") != std::string::npos);
    }
    // Its own budget for each candidate: keep_closed's rules are still evaluated (rule 2 only).
    CHECK(d["candidates"][1]["rules_broken"] == nlohmann::json::array({2}));
}

TEST_CASE("budgets: a decision's candidates share a budget of 10^8 operations, and those rated after it is spent fail safe") {
    static_assert(graph::Evaluator::max_decision_operations == 100'000'000);
    // Twenty candidates of some 9 million operations each: eleven are rated, and from the twelfth
    // on the rest fault, each decided by its rules and saying why.
    const std::filesystem::path dir = source_dir() / "tests" / "decide";
    const Run run = run_ethos(dir, "decide ../governor/decision_budget.policy --input decision_budget_heavy.json --format json");
    REQUIRE(run.exit_code == 0);
    const auto d = nlohmann::json::parse(run.output);
    REQUIRE(d["candidates"].size() == 20);
    for (std::size_t i = 0; i < 20; ++i) {
        const std::string explanation = d["candidates"][i]["explanation"];
        INFO("candidate ", i, ": ", explanation);
        const bool spent = explanation.find("the decision needs more than its budget of 100000000 operations") != std::string::npos;
        CHECK(spent == (i >= 11));
    }
    CHECK(d["candidates"][11]["explanation"] ==
          "Action b12 desirability: 1 from the rules alone (no rule broken). The evaluator `psrb` was not applied: the utility of `safety`: the "
          "decision needs more than its budget of 100000000 operations (at ../governor/decision_budget.policy:49:57).");
    // b02 … b11, rated in full and breaking no rule, and b12, whose rules alone give it 1.
    CHECK(d["recommended"].size() == 11);
}

TEST_CASE("budgets: a run's steps and decisions share its budget, and a run that needs more stops at the step that passes it") {
    static_assert(scenario::max_run_operations == 10'000'000'000);
    auto l = load_run(run_dir() / "budgets_world.scenario");
    REQUIRE_MESSAGE(l->interpreter, l->problems);
    scenario::Interpreter& interpreter = *l->interpreter;
    std::uint32_t notes = 0;
    while (l->run->scenarios[notes].name != "notes") ++notes;
    auto found = interpreter.setup(notes);
    REQUIRE(found);
    scenario::Setup setup = std::move(found).value();
    setup.steps = 5;   // each step writes 10^4 notes
    const scenario::Trace whole = interpreter.run(setup);
    REQUIRE(!whole.fault);
    CHECK(whole.notes.size() == 50'000);
    // It needs 201,663 operations (the agents' initial values, then 5 steps of some 40,000): on a
    // budget of exactly that it runs to its end, and on one operation less it stops in its last step.
    setup.max_operations = 201'663;
    CHECK(!interpreter.run(setup).fault);
    setup.max_operations = 201'662;
    const scenario::Trace cut = interpreter.run(setup);
    REQUIRE(cut.fault);
    CHECK(cut.steps_run == 5);
    CHECK(cut.fault->message == "the run needs more than its budget of 201662 operations");
    // The interpreter is reused: the run after one that stopped starts clean.
    setup.max_operations = scenario::max_run_operations;
    const scenario::Trace again = interpreter.run(setup);
    CHECK(!again.fault);
    CHECK(again.notes.size() == 50'000);
}

}  // namespace ethos::test
