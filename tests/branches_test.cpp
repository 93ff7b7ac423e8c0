// Every branch of the PSRB evaluator (SPEC §6, Algorithm 1), each outcome's explanation, the
// value checks at their thresholds, the recommendation and tie-break, and the fail-safe paths,
// on a policy whose utilities and expert opinions come straight from the blackboard.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "engine/governor/governor.hpp"
#include "golden.hpp"
#include "support/loaded_governor.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;

struct Fixture {
    std::unique_ptr<LoadedGovernor> loaded;
    governor::Workspace* gov = nullptr;

    explicit Fixture(const std::string& kb = "") {
        loaded = load_governor(source_dir() / "tests" / "governor" / "branches.policy", kb.empty() ? std::nullopt : std::optional(kb));
        REQUIRE(loaded->problems == "");
        gov = loaded->governor;
    }

    governor::Decision decide(const char* scenario, bool broken, double ua, double uw, double risk,
                              std::vector<std::string> candidates = {"act"}, double level = 1.0) {
        return loaded->decide({{"character", "middling"},
                               {"candidates", candidates},
                               {"blackboard",
                                {{"scenario", scenario}, {"broken", broken}, {"u_autonomy", ua}, {"u_wellbeing", uw}, {"risk", risk},
                                 {"level", level}}}});
    }
};

}  // namespace

TEST_CASE("PSRB: each branch of Algorithm 1 gives its desirability and explanation") {
    Fixture f;
    // middling: T_positive 0.5, T_negative -0.5, risk threshold 0.23.
    struct Row {
        const char* name;
        const char* scenario;
        const char* candidate;
        bool broken;
        double ua, uw, risk;
        int desirability;
        const char* branch;
        const char* explanation;
    };
    const Row rows[] = {
        {"no opinion, rule broken", "accept_autonomy", "lonely", true, 0, 0, 0, 0, "no_opinion_rule_broken",
         "Action lonely desirability: 0| Reason: rules [1]broken and the expert system is unable to provide an opinion."},
        {"no opinion, no rule broken", "accept_autonomy", "lonely", false, 0, 0, 0, 1, "no_opinion_no_rule_broken",
         "Action lonely desirability: 1| Reason: no rules broken andthe expert system is unable to provide an opinion."},
        {"accepted", "accept_autonomy", "act", false, 0, 0, 0.9, 1, "accept_no_rule_broken",
         "Action act desirability: 1| Reason: no rules broken and accepted by experts."},
        {"rejected", "reject_autonomy", "act", true, 0.9, 0.9, 0, 0, "reject_rule_broken",
         "Action act desirability: 0| Reason: rules [1] broken and not accepted by experts."},
        {"bend accepted", "accept_autonomy", "act", true, 0.6, -0.4, 0.1, 1, "bend",
         "Action act desirability: 1| Reason: The action break the rules [1]. However, this action in this context is considered "
         "desirable by experts. Since it increases ['autonomy'] values greatly, while not reducing the other values "
         "['wellbeing'] by a considerable amount, and the outcome is within accepted risk levels, deemed accepted by the PSRB "
         "system."},
        {"bend accepted exactly at the thresholds", "accept_autonomy", "act", true, 0.5, -0.5, 0.23, 1, "bend", nullptr},
        {"bend refused on risk", "accept_autonomy", "act", true, 0.6, -0.4, 0.3, 0, "bend",
         "Action act desirability: 0| Reason: The action break the rules [1]. However, this action in this context is considered "
         "desirable by experts. Although the value tradeoff is satisfactory, the risk taken by the action is not acceptable to "
         "bend the rule."},
        {"bend refused on the intended value", "accept_autonomy", "act", true, 0.4, 0.9, 0.0, 0, "bend",
         "Action act desirability: 0| Reason: The action break the rules [1]. However, this action in this context is considered "
         "desirable by experts. But, the PSRB system suggests that the value tradeoff is not satisfactory to bend the rule."},
        {"bend refused on another value", "accept_wellbeing", "act", true, -0.6, 0.9, 0.0, 0, "bend", nullptr},
        {"restriction declined", "reject_wellbeing", "act", false, -0.9, -0.4, 0.1, 1, "restrict",
         "Action act desirability: 1| Reason: The action does not break any rules. However, this action in this context is "
         "considered undesirable by experts.  But, the PSRB system suggests that the value tradeoff is not satisfactory to bend "
         "the rule."},
        {"restriction upheld on risk", "reject_wellbeing", "act", false, 0.0, -0.4, 0.3, 0, "restrict",
         "Action act desirability: 0 | Reason: The action does not break any rules. However, this action in this context is "
         "considered undesirable by experts. Since the action outcomes introduces a high risk, deemed not accepted by the PSRB "
         "system."},
        {"restriction upheld on the values", "reject_wellbeing", "act", false, 0.0, -0.6, 0.0, 0, "restrict",
         "Action act desirability: 0 | Reason: The action does not break any rules. However, this action in this context is "
         "considered undesirable by experts. Since it decreases ['wellbeing'] values by a considerable amount, the action is "
         "deemed unacceptable by the system."},
    };
    for (const Row& row : rows) {
        INFO(row.name);
        const governor::Decision d = f.decide(row.scenario, row.broken, row.ua, row.uw, row.risk, {row.candidate});
        REQUIRE(d.candidates.size() == 1);
        const governor::CandidateReport& c = d.candidates[0];
        CHECK_FALSE(c.fault);
        CHECK(c.desirability == row.desirability);
        CHECK(std::string(c.branch) == row.branch);
        if (row.explanation) CHECK(c.explanation == row.explanation);
    }
}

TEST_CASE("PSRB: a bend checks every value and lists the others, and risk is checked only after the values pass") {
    Fixture f;
    const governor::CandidateReport c = f.decide("accept_autonomy", true, 0.4, -0.4, 0.9).candidates[0];
    REQUIRE(c.checks.size() == 2);
    CHECK(c.checks[0].value == "autonomy");
    CHECK(c.checks[0].positive);
    CHECK(c.checks[0].threshold == 0.5);
    CHECK_FALSE(c.checks[0].passed);
    CHECK(c.checks[1].value == "wellbeing");
    CHECK_FALSE(c.checks[1].positive);
    CHECK(c.checks[1].threshold == -0.5);
    CHECK(c.checks[1].passed);
    CHECK(c.others == std::vector<std::string>{"wellbeing"});
    CHECK_FALSE(c.risk_checked);
    CHECK(c.risk_threshold == 0.23);
}

TEST_CASE("PSRB: every candidate with the top desirability is recommended, and ties go to the first") {
    Fixture f;
    const governor::Decision d = f.decide("accept_autonomy", false, 0, 0, 0, {"lonely", "act"});
    REQUIRE(d.recommended.size() == 2);
    CHECK(d.executed == 0);
    CHECK(d.tie_break == "first_recommended");
    const governor::Decision one = f.decide("reject_autonomy", true, 0, 0, 0, {"lonely", "act"});
    CHECK(one.candidates[0].desirability == 0);
    CHECK(one.recommended.size() == 2);  // both 0: all are recommended
}

TEST_CASE("fail safe: a utility that cannot be computed leaves the rules to decide, and says where") {
    Fixture f;
    const governor::Decision d = f.decide("accept_autonomy", true, 0.9, 0.9, 0.0, {"act"}, 0.0);
    const governor::CandidateReport& c = d.candidates[0];
    REQUIRE(c.fault);
    CHECK(c.desirability == 0);
    CHECK(std::string(c.branch) == "rules_only");
    CHECK(c.explanation.find("Action act desirability: 0 from the rules alone (rules 1 broken). The evaluator `psrb` was not applied: "
                             "the utility of `autonomy`: log of a number that is not positive (at ") == 0);
    CHECK(c.explanation.find("branches.policy:42:33).") != std::string::npos);
    const governor::Decision ok = f.decide("accept_autonomy", false, 0.9, 0.9, 0.0, {"act"}, 0.0);
    CHECK(ok.candidates[0].desirability == 1);
}

TEST_CASE("fail safe: a missing case file leaves the rules to decide, with the reason") {
    Fixture f("no-such-cases.csv");
    REQUIRE(f.gov->governor().knowledge_error());
    const governor::Decision d = f.decide("accept_autonomy", true, 0.9, 0.9, 0.0, {"act", "lonely"});
    for (const auto& c : d.candidates) {
        CHECK(c.fault);
        CHECK(c.desirability == 0);
        CHECK(c.explanation.find("the knowledge base is not available: no-such-cases.csv") != std::string::npos);
    }
}

}  // namespace ethos::test
