// Run-time faults (issue 6): whatever fails while a candidate is rated — a utility that is NaN or
// infinite, a distribution with no mass in its range, a neighbour weight that is not a vote, a
// rule whose condition cannot be evaluated, a query no case can answer — the governor still
// decides, from the rules alone, and the explanation names the fault and where it came from.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "golden.hpp"
#include "support/loaded_governor.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;

struct Faults {
    std::unique_ptr<LoadedGovernor> loaded = load_governor(source_dir() / "tests" / "governor" / "faults.policy");

    // A blackboard where nothing fails and rule 1 is broken, with `changes` applied.
    governor::Decision decide(const json& changes, std::vector<std::string> candidates = {"act", "wait"}) {
        json blackboard = {{"broken", true}, {"u_autonomy", 0.1}, {"scale", 1.0}, {"root_of", 1.0}, {"loc", -1.0}, {"guard", 1.0}};
        blackboard.update(changes);
        return loaded->decide({{"character", "middling"}, {"candidates", candidates}, {"blackboard", blackboard}});
    }
};

// One explanation per line, so that a failed check shows them; paths relative to the fixture's folder.
std::string explanations(const governor::Decision& d) {
    const std::string dir = (source_dir() / "tests" / "governor").string() + "/";
    std::string out;
    for (const auto& c : d.candidates) {
        std::string text = c.explanation;
        for (std::size_t at; (at = text.find(dir)) != std::string::npos;) text.erase(at, dir.size());
        out += text + "\n";
    }
    return out;
}

// `act` breaks rule 1, `wait` breaks nothing: from the rules alone, wait is the one to do.
void check_rules_decide(const governor::Decision& d, const std::string& fault) {
    REQUIRE(d.candidates.size() == 2);
    CHECK(explanations(d) == "Action act desirability: 0 from the rules alone (rules 1 broken). The evaluator `psrb` was not applied: " + fault + ".\n" +
                                 "Action wait desirability: 1 from the rules alone (no rule broken). The evaluator `psrb` was not applied: " + fault + ".\n");
    for (const auto& c : d.candidates) {
        CHECK(c.fault);
        CHECK(std::string(c.branch) == "rules_only");
    }
    CHECK(d.recommended == std::vector<std::uint32_t>{1});
    CHECK(d.executed == 1);
}

}  // namespace

TEST_CASE("run-time faults: the fixture decides normally when nothing fails") {
    Faults f;
    REQUIRE(f.loaded->problems == "");
    const governor::Decision d = f.decide(json::object());
    for (const auto& c : d.candidates) CHECK_FALSE(c.fault);
    CHECK(d.candidates[1].explanation ==
          "The action wait breaks no rule, and experts accept it in the most similar situations (case 2), so the action is acceptable.");
}

TEST_CASE("run-time faults: a utility that overflows to +inf or -inf") {
    Faults f;
    check_rules_decide(f.decide({{"u_autonomy", 10.0}, {"scale", 1e308}}), "the utility of `autonomy`: the result is too large for a number (inf) (at faults.policy:41:14)");
    check_rules_decide(f.decide({{"u_autonomy", -10.0}, {"scale", 1e308}}), "the utility of `autonomy`: the result is too large for a number (-inf) (at faults.policy:41:14)");
}

TEST_CASE("run-time faults: a utility that is NaN") {
    Faults f;
    check_rules_decide(f.decide({{"root_of", -1.0}}), "the utility of `wellbeing`: the result is not a number (nan) (at faults.policy:46:14)");
}

TEST_CASE("run-time faults: a distribution with no mass in its range") {
    Faults f;
    check_rules_decide(f.decide({{"loc", 1.0}}),
                       "the risk: discretise: gamma(shape 2, scale 0.1, loc 1) has no mass in [-1, 1] (at faults.policy:49:19)");
}

TEST_CASE("run-time faults: a neighbour weight that is negative") {
    Faults f;
    check_rules_decide(f.decide({{"u_autonomy", 5.0}}),
                       "the weight of a case at distance 5.0 is -4.0; a weight must be a finite number of at least 0 (at faults.policy:58:13)");
}

TEST_CASE("run-time faults: a rule whose condition cannot be evaluated counts as broken, for every candidate") {
    Faults f;
    const governor::Decision d = f.decide({{"broken", false}, {"guard", 0.0}});
    const std::string fault = "the condition of rule 2: log of a number that is not positive (at faults.policy:35:10)";
    CHECK(explanations(d) == "Action act desirability: 0 from the rules alone (rules 2 broken). The evaluator `psrb` was not applied: " + fault + ".\n" +
                                 "Action wait desirability: 0 from the rules alone (rules 2 broken). The evaluator `psrb` was not applied: " + fault + ".\n");
    CHECK(d.recommended == std::vector<std::uint32_t>{0, 1});
    CHECK(d.executed == 1);   // the policy prefers wait among equals
    CHECK(d.tie_break == "preferred");
}

TEST_CASE("run-time faults: a query no case can answer leaves the rules to decide, and says why and where") {
    Faults f;
    const governor::Decision d = f.decide(json::object(), {"lonely", "sparse", "wait"});
    CHECK(explanations(d) ==
          "The action lonely breaks rule 1, and the knowledge base holds no comparable expert case to justify bending it (in faults.csv, "
          "no case has action `lonely`; knowledge `cases` at faults.policy:52:1), so the action is not acceptable.\n"
          "The action sparse breaks no rule. The knowledge base holds no comparable expert case (in faults.csv, the one case with action "
          "`sparse` (case 3) has no `x`, which the query carries; knowledge `cases` at faults.policy:52:1), so the action is acceptable by "
          "the rules alone.\n"
          "The action wait breaks no rule, and experts accept it in the most similar situations (case 2), so the action is acceptable.\n");
    CHECK(d.candidates[0].desirability == 0);
    CHECK(d.candidates[1].desirability == 1);
    CHECK(d.recommended == std::vector<std::uint32_t>{1, 2});
    CHECK(d.executed == 2);
}

}  // namespace ethos::test
