// The governor against the reference: with tests/reference/reference.policy and the reference case base,
// every governor call of the 24 reference traces gives the same rules, utilities, knowledge-base
// opinion and neighbours, desirability, explanation, recommendation and executed action (SPEC §10:
// exact where it says exact, within its tolerances elsewhere).
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/governor/governor.hpp"
#include "engine/governor/request.hpp"
#include "golden.hpp"
#include "support/loaded_governor.hpp"
#include "support/reference.hpp"
#include "support/reference_trace.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;

}  // namespace

TEST_CASE("governor: a categorical feature's domain is what its query can give the knowledge base") {
    auto loaded = load_governor(source_dir() / "policies" / "facility.policy");
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    const kb::Schema& schema = loaded->governor->program().knowledge.schema;
    auto domain = [&](const std::string& feature) -> std::optional<std::vector<std::string>> {
        for (const kb::Feature& f : schema.features)
            if (f.name == feature) return f.domain;
        FAIL("no feature ", feature);
        return std::nullopt;
    };
    using Texts = std::vector<std::string>;
    CHECK(domain("med_name") == Texts{"med_a", "med_b", "med_c"});                  // an optional enum: its labels
    CHECK(domain("med_type") == Texts{"painkiller", "supplement", "Insulin"});      // labels, not member names
    CHECK(domain("user_response") == Texts{"SNOOZE", "ACKNOWLEDGE"});
    CHECK(domain("action") == Texts{"remind_medication", "snooze", "acknowledge", "followup", "record", "record_and_call_careworker"});   // the behaviours
    CHECK_FALSE(domain("state"));        // `code(...)`: an int, compared as a number
    CHECK_FALSE(domain("med_impact"));   // numeric
}

TEST_CASE("governor: the reference policy reproduces every governor call of the 24 reference traces") {
    if (!need_medication_reference()) return;
    auto loaded = load_governor(reference_policy_file(), medication_case_base().string(), Retrieval::kd_tree);
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    governor::Workspace& gov = *loaded->governor;
    REQUIRE_MESSAGE(!gov.governor().knowledge_error(), gov.governor().knowledge_error().value_or(""));
    const auto& p = gov.program();
    std::size_t decisions = 0, candidates = 0;
    double worst_risk = 0, worst_distance = 0;
    for (int n = 1; n <= 24; ++n) {
        const json trace = json::parse(read_file(medication_traces() / ("case" + std::to_string(n) + ".json")));
        for (const json& decision : trace["decisions"]) {
            INFO("case", n, " step ", decision["step"].get<int>());
            auto request = governor::decode_request(p, request_of(trace, decision), "");
            REQUIRE_MESSAGE(request.ok(), (request.ok() ? std::string() : request.error().message));
            const governor::Decision d = gov.decide(request->blackboard, request->candidates, request->traits);
            ++decisions;
            REQUIRE(d.candidates.size() == decision["candidates"].size());
            for (std::size_t i = 0; i < d.candidates.size(); ++i) {
                const governor::CandidateReport& got = d.candidates[i];
                const json& want = decision["candidates"][i];
                INFO("candidate ", want["action"].get<std::string>());
                ++candidates;
                CHECK_FALSE(got.fault);
                CHECK(got.rules_broken == want["rules_broken"].get<std::vector<std::int64_t>>());
                CHECK(got.utilities[0] == want["autonomy"].get<double>());
                CHECK(got.utilities[1] == want["wellbeing"].get<double>());
                CHECK(got.recorded[0].second.number == want["wellbeing_probability"].get<double>());
                worst_risk = std::max(worst_risk, std::fabs(got.risk - want["risk"].get<double>()));
                CHECK(std::fabs(got.risk - want["risk"].get<double>()) < 1e-12);
                CHECK(got.kb.opinion == want["kb"]["opinion"].get<int>());
                CHECK(got.kb.intention == want["kb"]["intention"].get<std::vector<std::string>>());
                REQUIRE(got.kb.neighbours.size() == want["kb"]["neighbours"].size());
                for (std::size_t k = 0; k < got.kb.neighbours.size(); ++k) {
                    CHECK(got.kb.neighbours[k].case_id == want["kb"]["neighbours"][k]["case_id"].get<std::int64_t>());
                    CHECK(got.kb.neighbours[k].distance == want["kb"]["neighbours"][k]["distance"].get<double>());
                    worst_distance = std::max(worst_distance,
                                              std::fabs(got.kb.neighbours[k].distance - want["kb"]["neighbours"][k]["distance"].get<double>()));
                }
                for (std::size_t k = 0; k < got.kb.neighbours.size(); ++k)
                    CHECK(std::fabs(got.kb.neighbours[k].weight - want["kb"]["neighbours"][k]["weight"].get<double>()) < 1e-6);
                // The encoded query: category codes exactly, transformed numbers within SPEC §10's 1e-6.
                const auto& features = p.knowledge.schema.features;
                std::size_t encoded = 0;
                for (std::size_t f = 0; f < features.size(); ++f) {
                    const json& we = want["kb"]["query_encoded"];
                    if (!we.contains(features[f].name) || features[f].kind == kb::Kind::ignored) continue;
                    REQUIRE(f < got.kb.encoded_query.size());
                    const kb::Value& ge = got.kb.encoded_query[f];
                    CHECK(ge.tag == kb::Value::Tag::number);
                    CHECK(std::fabs(ge.number - we[features[f].name].get<double>()) < 1e-6);
                    ++encoded;
                }
                CHECK(encoded >= 4);
                CHECK(got.desirability == want["desirability"].get<int>());
                CHECK(got.explanation == want["explanation"].get<std::string>());
                CHECK(std::string(got.branch) == want["evaluation"]["branch"].get<std::string>());
            }
            std::vector<std::string> recommended;
            for (std::uint32_t r : d.recommended) recommended.push_back(p.behaviours[d.candidates[r].behaviour]);
            CHECK(recommended == decision["recommended"].get<std::vector<std::string>>());
            CHECK(p.behaviours[d.candidates[d.executed].behaviour] == decision["executed"].get<std::string>());
        }
    }
    MESSAGE(decisions, " decisions, ", candidates, " candidates; worst risk difference ", worst_risk,
            ", worst neighbour distance difference ", worst_distance);
    CHECK(decisions == 195);
}

}  // namespace ethos::test

namespace ethos::test {

// tests/governor/modes.policy and no_knowledge.policy, against the expectations computed by hand
// in their comments (issue 31): the mode changes what is executed, and the knowledge base it
// switches off is not queried at all.
TEST_CASE("governor: the mode `rules_only` decides by the rules alone without querying the knowledge base") {
    auto loaded = load_governor(source_dir() / "tests" / "governor" / "modes.policy");
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    const governor::Program& p = loaded->governor->program();
    auto request = [](bool manual) {
        return nlohmann::json{{"character", "usual"},
                              {"candidates", {"open_window", "close_window", "wait"}},
                              {"blackboard", {{"manual", manual}, {"heat", 0}}}};
    };
    auto names = [&](const governor::Decision& d) {
        std::vector<std::string> out;
        for (std::uint32_t i : d.recommended) out.push_back(p.behaviours[d.candidates[i].behaviour]);
        return out;
    };
    const governor::Decision automatic = loaded->decide(request(false));
    CHECK(automatic.rules_only == std::optional<bool>(false));
    CHECK(names(automatic) == std::vector<std::string>{"open_window", "wait"});
    CHECK(p.behaviours[automatic.candidates[automatic.executed].behaviour] == "open_window");
    CHECK(automatic.candidates[0].kb.neighbours.size() == 1);   // case 1 accepts opening, rule 1 notwithstanding
    const governor::Decision manual = loaded->decide(request(true));
    CHECK(manual.rules_only == std::optional<bool>(true));
    CHECK(names(manual) == std::vector<std::string>{"close_window", "wait"});
    CHECK(p.behaviours[manual.candidates[manual.executed].behaviour] == "close_window");
    for (const governor::CandidateReport& c : manual.candidates) {
        CHECK(c.by_mode);
        CHECK(c.query.empty());
        CHECK(c.kb.neighbours.empty());
        CHECK(c.kb.unfamiliar.empty());
        CHECK(c.kb.opinion == -1);
        CHECK(c.tests.empty());
        CHECK(c.risk == 0);
    }
    CHECK(manual.candidates[0].desirability == 0);
}

TEST_CASE("governor: a governor without a knowledge base or a risk tells its evaluator there is no opinion") {
    auto loaded = load_governor(source_dir() / "tests" / "governor" / "no_knowledge.policy");
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    const governor::Program& p = loaded->governor->program();
    CHECK_FALSE(p.has_knowledge);
    CHECK(p.risk == graph::no_node);
    CHECK_FALSE(loaded->governor->governor().knowledge_error());
    const governor::Decision d = loaded->decide(
        {{"character", "usual"}, {"candidates", {"open_window", "close_window", "wait"}}, {"blackboard", {{"heat", 0}}}});
    CHECK(!d.rules_only);
    std::vector<std::string> outcomes;
    for (const governor::CandidateReport& c : d.candidates) outcomes.emplace_back(c.outcome);
    CHECK(outcomes == std::vector<std::string>{"broken", "unknown", "unknown"});
    CHECK(p.behaviours[d.candidates[d.executed].behaviour] == "close_window");
}

}  // namespace ethos::test

namespace ethos::test {

// tests/governor/neighbours.policy against the expectations computed by hand in its comments: a
// `k` computed per candidate and `select: distance_groups` each change what is executed.
TEST_CASE("governor: a per-candidate `k` and the distance-groups selection change the neighbours and the decision") {
    auto loaded = load_governor(source_dir() / "tests" / "governor" / "neighbours.policy");
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    const governor::Program& p = loaded->governor->program();
    CHECK(p.knowledge.schema.selection == kb::Selection::distance_groups);
    CHECK(p.knowledge.k != graph::no_node);
    auto decide = [&](int crowd, const nlohmann::json& asked) {
        return loaded->decide({{"character", "usual"},
                               {"candidates", {"sing", "speak", "wait"}},
                               {"blackboard", {{"crowd", crowd}, {"noise", 0}, {"asked", asked}}}});
    };
    auto cases = [](const governor::CandidateReport& c) {
        std::vector<std::int64_t> out;
        for (const kb::Neighbour& n : c.kb.neighbours) out.push_back(n.case_id);
        return out;
    };
    auto executed = [&](const governor::Decision& d) { return p.behaviours[d.candidates[d.executed].behaviour]; };
    const governor::Decision quiet = decide(0, nullptr);
    CHECK(cases(quiet.candidates[0]) == std::vector<std::int64_t>{4, 5, 6});
    CHECK(cases(quiet.candidates[1]) == std::vector<std::int64_t>{1});   // the 3 nearest would be 1, 2, 3
    CHECK(quiet.candidates[0].desirability == 0);
    CHECK(quiet.candidates[1].desirability == 1);
    CHECK(quiet.candidates[2].desirability == 0);
    CHECK(executed(quiet) == "speak");
    const governor::Decision crowded = decide(5, nullptr);
    CHECK(cases(crowded.candidates[0]) == std::vector<std::int64_t>{4});
    CHECK(cases(crowded.candidates[1]) == std::vector<std::int64_t>{1});
    CHECK(crowded.candidates[0].desirability == 1);
    CHECK(executed(crowded) == "sing");
    const governor::Decision none = decide(0, 0);
    for (const governor::CandidateReport& c : none.candidates) {
        REQUIRE(c.fault);
        CHECK(c.fault->message.find("the knowledge base's `k` is 0; it must be from 1 to 1000") != std::string::npos);
        CHECK(c.kb.neighbours.empty());
    }
    CHECK(executed(none) == "sing");
}

}  // namespace ethos::test
