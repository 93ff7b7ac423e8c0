// The two ways into a decision agree, and agree with the reference: for every governor call of
// the 24 reference traces, a blackboard built from the JSON request (ethos::read_request) and one
// set through handles resolved once give the same decision, field by field, and that decision is
// the reference's (rules, utilities, risk, opinion, neighbours, desirability, explanation,
// recommendation, executed action).
#include <cmath>

#include "support.hpp"

namespace ethos::api_test {
namespace {

// The reference's branch names and the outcomes each allows.
bool outcome_in_branch(std::string_view o, const std::string& branch) {
    if (branch == "no_opinion_rule_broken") return o == "no_opinion_broken";
    if (branch == "no_opinion_no_rule_broken") return o == "no_opinion";
    if (branch == "accept_no_rule_broken") return o == "accepted";
    if (branch == "reject_rule_broken") return o == "rejected";
    if (branch == "bend") return o == "bend_accepted" || o == "bend_risk" || o == "bend_values";
    if (branch == "restrict") return o == "restrict_declined" || o == "restrict_risk" || o == "restrict_values";
    return false;
}

std::string tie_break_of(const std::string& reference) { return reference == "user_command" ? "preferred" : reference; }

// The decision against the trace's expected outputs.
void check_against_reference(const Policy& p, const Decision& d, const Call& call) {
    const json& want = call.decision;
    REQUIRE(d.size() == want["candidates"].size());
    const std::vector<std::string> values = p.values();
    REQUIRE(values == std::vector<std::string>{"autonomy", "wellbeing"});
    for (std::size_t i = 0; i < d.size(); ++i) {
        const Candidate c = d.candidate(i);
        const json& w = want["candidates"][i];
        INFO("candidate ", w["action"].get<std::string>());
        CHECK(c.name() == w["action"].get<std::string>());
        CHECK_FALSE(c.fault());
        CHECK(std::vector<std::int64_t>(c.rules_broken().begin(), c.rules_broken().end()) == w["rules_broken"].get<std::vector<std::int64_t>>());
        REQUIRE(c.utilities().size() == 2);
        CHECK(c.utilities()[0] == w["autonomy"].get<double>());
        CHECK(c.utilities()[1] == w["wellbeing"].get<double>());
        CHECK(std::fabs(c.risk() - w["risk"].get<double>()) < 1e-12);
        CHECK(c.opinion() == w["kb"]["opinion"].get<int>());
        CHECK(std::vector<std::string>(c.intention().begin(), c.intention().end()) == w["kb"]["intention"].get<std::vector<std::string>>());
        REQUIRE(c.neighbour_count() == w["kb"]["neighbours"].size());
        for (std::size_t k = 0; k < c.neighbour_count(); ++k) {
            const Neighbour n = c.neighbour(k);
            const json& wn = w["kb"]["neighbours"][k];
            CHECK(n.case_id == wn["case_id"].get<std::int64_t>());
            CHECK(std::fabs(n.distance - wn["distance"].get<double>()) < 1e-6);
            CHECK(std::fabs(n.weight - wn["weight"].get<double>()) < 1e-6);
            CHECK(n.label == wn["acceptability"].get<int>());
        }
        CHECK(c.desirability() == w["desirability"].get<int>());
        CHECK(c.explanation() == w["explanation"].get<std::string>());
        CHECK_MESSAGE(outcome_in_branch(c.outcome(), w["evaluation"]["branch"].get<std::string>()),
                      c.outcome(), " for branch ", w["evaluation"]["branch"].get<std::string>());
    }
    std::vector<std::string> recommended;
    for (std::uint32_t r : d.recommended()) recommended.emplace_back(d.candidate(r).name());
    CHECK(recommended == want["recommended"].get<std::vector<std::string>>());
    CHECK(d.candidate(d.executed()).name() == want["executed"].get<std::string>());
    CHECK(p.behaviour_name(*d.executed_behaviour()) == want["executed"].get<std::string>());
    CHECK(std::string(d.tie_break()) == tie_break_of(want["tie_break"].get<std::string>()));
}

}  // namespace

TEST_CASE("api: JSON requests and handles give identical decisions on every reference governor call, and the reference's") {
    if (!need_medication_reference()) return;
    const Policy& p = reference_policy();
    REQUIRE_FALSE(p.knowledge_error());
    const Handles h(p);
    Decider json_decider(p), handle_decider(p);
    Blackboard reused(p);   // one blackboard for the whole run, as a robot keeps it
    std::size_t calls = 0, candidates = 0;
    for (const Call& call : reference_calls()) {
        INFO("case", call.trace, " step ", call.step);
        ++calls;
        // JSON
        Request request = must(read_request(p, call.request));
        CHECK(request.candidates == h.candidates(call));
        // Handles: a fresh blackboard, and the long-lived one.
        Blackboard fresh(p);
        h.fill(fresh, call);
        must_ok(fresh.complete());
        h.fill(reused, call);
        must_ok(reused.complete());
        const Character character = character_of(p, call);
        CHECK(character.traits == request.character.traits);
        CHECK(must(p.character(call.label)).traits == character.traits);

        must_ok(json_decider.decide(request.blackboard, request.candidates, request.character));
        const json by_json = snapshot(p, json_decider.decision());
        const std::string json_dump = to_json(json_decider.decision()).dump();

        const std::vector<Behaviour> cands = h.candidates(call);
        must_ok(handle_decider.decide(fresh, cands, character));
        const json by_handles = snapshot(p, handle_decider.decision());
        CHECK_MESSAGE(by_handles == by_json, "handles:\n", by_handles.dump(1), "\njson:\n", by_json.dump(1));
        CHECK(to_json(handle_decider.decision()).dump() == json_dump);
        check_against_reference(p, handle_decider.decision(), call);
        candidates += handle_decider.decision().size();

        // The same decider, now on the reused blackboard, then on the JSON one.
        must_ok(json_decider.decide(reused, cands, must(p.character(call.label))));
        CHECK(snapshot(p, json_decider.decision()) == by_json);
        check_against_reference(p, json_decider.decision(), call);
    }
    MESSAGE(calls, " governor calls, ", candidates, " candidates");
    CHECK(calls == 195);
}

}  // namespace ethos::api_test
