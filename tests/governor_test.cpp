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
