// The hand-written yardstick of bench/baseline (never used by the engine) against the reference:
// every governor call of the 24 reference traces, field by field, exactly (SPEC §10), except the
// risk, which SPEC §10 compares within 1e-12 for a Gamma CDF other than scipy's own Cephes variant.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "bench/baseline/medication.hpp"
#include "golden.hpp"
#include "support/reference.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;
namespace bl = ethos::baseline;

std::vector<std::int64_t> rules_of(std::uint8_t mask) {
    std::vector<std::int64_t> out;
    for (int id = 1; id <= 3; ++id)
        if (mask & (1u << (id - 1))) out.push_back(id);
    return out;
}

std::vector<std::string> values_of(std::uint8_t mask) {
    std::vector<std::string> out;
    if (mask & bl::kAutonomyBit) out.emplace_back("autonomy");
    if (mask & bl::kWellbeingBit) out.emplace_back("wellbeing");
    return out;
}

}  // namespace

TEST_CASE("baseline: the medication yardstick reproduces every governor call of the 24 reference traces") {
    if (!need_medication_reference()) return;
    std::string error;
    const std::optional<bl::Medication> loaded = bl::Medication::load(medication_case_base(), error);
    REQUIRE_MESSAGE(loaded.has_value(), error);
    const bl::Medication& m = *loaded;
    std::size_t calls = 0, matched = 0, candidates = 0, exact_risks = 0;
    double worst_risk = 0;
    for (int n = 1; n <= 24; ++n) {
        const json trace = json::parse(read_file(medication_traces() / ("case" + std::to_string(n) + ".json")));
        for (const json& decision : trace["decisions"]) {
            INFO("case", n, " step ", decision["step"].get<int>());
            ++calls;
            bool ok = true;
            auto same = [&ok](bool b) {
                ok = ok && b;
                return b;
            };
            const bl::Request req = bl::request_of(trace, decision);
            bl::Decision d;
            m.decide(req.blackboard, req.candidates, req.character, d);
            REQUIRE(d.valid);
            REQUIRE(d.count == decision["candidates"].size());
            std::vector<std::string> recommended;
            for (std::size_t i = 0; i < d.count; ++i) {
                const bl::Rated& got = d.candidates[i];
                const json& want = decision["candidates"][i];
                INFO("candidate ", i, " ", want["action"].get<std::string>());
                ++candidates;
                if (d.recommended & (1u << i)) recommended.emplace_back(bl::name(got.action));
                CHECK(same(bl::name(got.action) == want["action"].get<std::string>()));
                CHECK(same(rules_of(got.rules_broken) == want["rules_broken"].get<std::vector<std::int64_t>>()));
                CHECK(same(got.autonomy == want["autonomy"].get<double>()));
                CHECK(same(got.wellbeing == want["wellbeing"].get<double>()));
                CHECK(same(got.wellbeing_probability == want["wellbeing_probability"].get<double>()));
                // Boost's gamma_p at setup, not scipy's Cephes variant: SPEC §10's 1e-12.
                const double risk_difference = std::fabs(got.risk - want["risk"].get<double>());
                worst_risk = std::max(worst_risk, risk_difference);
                if (risk_difference == 0) ++exact_risks;
                CHECK(same(risk_difference < 1e-12));
                CHECK(same(got.risk_bin == want["risk_bin"].get<int>()));
                const json& kb = want["kb"];
                CHECK(same(got.opinion == kb["opinion"].get<int>()));
                // A set: the trace records it sorted, and its printed order is the hash seed's (§9.4).
                CHECK(same(values_of(got.intention) == kb["intention"].get<std::vector<std::string>>()));
                CHECK(same(got.neighbour_count == kb["neighbours"].size()));
                for (std::size_t k = 0; k < got.neighbour_count && k < kb["neighbours"].size(); ++k) {
                    CHECK(same(got.neighbour_ids[k] == kb["neighbours"][k]["case_id"].get<int>()));
                    CHECK(same(got.neighbour_distances[k] == kb["neighbours"][k]["distance"].get<double>()));
                }
                CHECK(same(got.votes[0] == kb["votes"]["0"].get<double>()));
                CHECK(same(got.votes[1] == kb["votes"]["1"].get<double>()));
                CHECK(same(got.desirability == want["desirability"].get<int>()));
                const json& ev = want["evaluation"];
                CHECK(same(bl::name(got.branch) == ev["branch"].get<std::string>()));
                CHECK(same(got.check_count == ev["value_checks"].size()));
                for (std::size_t k = 0; k < got.check_count && k < ev["value_checks"].size(); ++k) {
                    const bl::ValueCheck& c = got.checks[k];
                    const json& w = ev["value_checks"][k];
                    CHECK(same(values_of(c.value == bl::Value::autonomy ? bl::kAutonomyBit : bl::kWellbeingBit)[0] == w["value"].get<std::string>()));
                    CHECK(same(c.utility == w["utility"].get<double>()));
                    CHECK(same((c.kind == bl::ThresholdKind::t_pos ? "T_pos" : "T_neg") == w["threshold_kind"].get<std::string>()));
                    CHECK(same(c.threshold == w["threshold"].get<double>()));
                    CHECK(same(c.passed == w["passed"].get<bool>()));
                }
                if (!ev["risk_threshold"].is_null()) CHECK(same(got.risk_threshold == ev["risk_threshold"].get<double>()));
                CHECK(same(got.risk_checked == ev["risk_checked"].get<bool>()));
                CHECK(same(m.explain(d, i) == want["explanation"].get<std::string>()));
            }
            CHECK(same(recommended == decision["recommended"].get<std::vector<std::string>>()));
            CHECK(same(bl::name(d.candidates[d.executed].action) == decision["executed"].get<std::string>()));
            CHECK(same(bl::name(d.tie_break) == decision["tie_break"].get<std::string>()));
            if (ok) ++matched;
        }
    }
    MESSAGE(matched, " of ", calls, " governor calls matched (", candidates, " candidates); risk exact in ", exact_risks,
            ", worst risk difference ", worst_risk);
    CHECK(calls == 195);
    CHECK(matched == calls);
}

TEST_CASE("baseline: the medication yardstick refuses a call outside the domain its caches cover") {
    if (!need_medication_reference()) return;
    std::string error;
    const std::optional<bl::Medication> loaded = bl::Medication::load(medication_case_base(), error);
    REQUIRE_MESSAGE(loaded.has_value(), error);
    bl::Blackboard bb;
    bb.reminder = bl::Reminder{bl::ReminderState::acknowledged, 0, bl::Medicine::med_b, 2, 1};
    bb.time_since_reminder = 3;
    const std::vector<bl::Action> candidates = {bl::Action::followup, bl::Action::record, bl::Action::record_and_call_careworker};
    const bl::Character ch{4, 7, 5};
    bl::Decision d;
    loaded->decide(bb, candidates, ch, d);
    CHECK(d.valid);
    CHECK(d.count == 3);
    bb.reminder->followups = bl::kMaxCount + 1;
    loaded->decide(bb, candidates, ch, d);
    CHECK(!d.valid);
    CHECK(d.count == 0);
    bb.reminder->followups = 2;
    bb.missed = bl::kMaxMissed + 1;
    loaded->decide(bb, candidates, ch, d);
    CHECK(!d.valid);
    bb.missed = 0;
    loaded->decide(bb, std::span<const bl::Action>(), ch, d);
    CHECK(!d.valid);
}

}  // namespace ethos::test
