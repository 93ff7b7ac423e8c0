// Values that move: a Policy moved or copied keeps working, a Decider moved after a decision keeps
// it and decides again, a Blackboard copy is independent of its original, and explanations (rendered
// on request) do not need the blackboard, the Policy handle or the request they came from.
#include <optional>

#include "support.hpp"

namespace ethos::api_test {
namespace {

// A call of the reference traces with several candidates and a reminder: case1 step 10
// (followup, record, record_and_call_careworker).
const Call& multi_candidate_call() {
    for (const Call& c : reference_calls())
        if (c.trace == 1 && c.step == 10) return c;
    FAIL("case1 step 10 is not in the traces");
    throw;   // unreachable
}

json decide_once(const Policy& p, const Call& call) {
    Decider d(p);
    Request r = must(read_request(p, call.request));
    must_ok(d.decide(r.blackboard, r.candidates, r.character));
    return snapshot(p, d.decision());
}

}  // namespace

TEST_CASE("api: a moved Policy and a copied one keep deciding") {
    if (!need_medication_reference()) return;
    const Call& call = multi_candidate_call();
    const json want = decide_once(reference_policy(), call);
    REQUIRE(want["candidates"].size() == 3);

    Policy original = load_reference_policy();
    const Policy copy = original;                // copies share the policy
    Policy moved = std::move(original);
    CHECK(moved.name() == "reference_governor");
    CHECK(copy.name() == "reference_governor");
    CHECK(decide_once(moved, call) == want);
    CHECK(decide_once(copy, call) == want);

    // Move-assigned over another policy.
    Policy target = load_policy(source_dir() / "policies" / "facility.policy");
    CHECK(target.name() == "facility_governor");
    target = std::move(moved);
    CHECK(target.name() == "reference_governor");
    CHECK(decide_once(target, call) == want);

    // Handles of one copy serve the other: they are the same policy.
    Blackboard bb(copy);
    Handles(target).fill(bb, call);
    Decider d(target);
    must_ok(d.decide(bb, Handles(copy).candidates(call), must(target.character(call.label))));
    CHECK(snapshot(target, d.decision()) == want);
}

TEST_CASE("api: a Decider keeps its Policy alive, and a moved Decider keeps its decision and decides again") {
    if (!need_medication_reference()) return;
    const Call& call = multi_candidate_call();
    const json want = decide_once(reference_policy(), call);

    std::optional<Decider> first;
    std::optional<Request> request;
    {
        const Policy p = load_reference_policy();
        first.emplace(p);
        request.emplace(must(read_request(p, call.request)));
    }   // the only Policy handle is gone: the decider and the blackboard hold the policy
    must_ok(first->decide(request->blackboard, request->candidates, request->character));
    const Decision& before = first->decision();
    CHECK(snapshot(first->policy(), before) == want);

    Decider second = std::move(*first);
    first.reset();
    CHECK(second.policy().name() == "reference_governor");
    CHECK(snapshot(second.policy(), second.decision()) == want);
    CHECK(&second.decision() == &before);   // the decision is the decider's own, wherever it moves
    // Decides again, once moved, on a blackboard built through handles.
    Blackboard bb(second.policy());
    const Handles h(second.policy());
    h.fill(bb, call);
    must_ok(second.decide(bb, h.candidates(call), must(second.policy().character(call.label))));
    CHECK(snapshot(second.policy(), second.decision()) == want);

    // Move assignment over a decider of another policy.
    Decider third(load_policy(source_dir() / "policies" / "facility.policy"));
    CHECK(third.policy().name() == "facility_governor");
    third = std::move(second);
    CHECK(third.policy().name() == "reference_governor");
    CHECK(snapshot(third.policy(), third.decision()) == want);
    must_ok(third.decide(request->blackboard, request->candidates, request->character));
    CHECK(snapshot(third.policy(), third.decision()) == want);
}

TEST_CASE("api: explanations rendered after the blackboard and the request are gone are still right") {
    if (!need_medication_reference()) return;
    const Policy& p = reference_policy();
    const Handles h(p);
    Decider d(p);
    for (const Call& call : reference_calls()) {
        if (call.decision["candidates"].size() < 2) continue;   // the calls where explanations differ most
        INFO("case", call.trace, " step ", call.step);
        {
            auto bb = std::make_unique<Blackboard>(p);
            h.fill(*bb, call);
            must_ok(d.decide(*bb, h.candidates(call), character_of(p, call)));
            // Overwrite what the decision was made from before destroying it: the explanation
            // must come from the decision's own copy.
            must_ok(bb->set(h.followups, 1000));
            must_ok(bb->set(h.took_meds, true));
        }
        const Decision& decision = d.decision();
        for (std::size_t i = 0; i < decision.size(); ++i)
            CHECK(decision.candidate(i).explanation() == call.decision["candidates"][i]["explanation"].get<std::string>());
    }
    // The same through a JSON request whose Request (blackboard, candidates, character) is gone.
    const Call& call = multi_candidate_call();
    {
        Request r = must(read_request(p, call.request));
        must_ok(d.decide(r.blackboard, r.candidates, r.character));
    }
    const std::string text = d.decision().text();
    for (const json& c : call.decision["candidates"]) {
        const std::string e = c["explanation"].get<std::string>();
        CHECK_MESSAGE(text.find(e) != std::string::npos, "text:\n", text, "\nmissing: ", e);
    }
}

TEST_CASE("api: a Blackboard copy does not change with its original (records are shared values)") {
    if (!need_medication_reference()) return;
    const Policy& p = reference_policy();
    const Handles h(p);
    const Call& call = multi_candidate_call();
    const json want = decide_once(p, call);

    Blackboard original(p);
    h.fill(original, call);
    Blackboard copy(original);
    Blackboard assigned(p);
    assigned = original;
    // Change a field of the record, and the record as a whole, in the original only.
    must_ok(original.set(h.followups, 7));
    must_ok(original.set(h.state, h.states.at(1)));
    Decider d(p);
    const std::vector<Behaviour> cands = h.candidates(call);
    const Character c = must(p.character(call.label));
    must_ok(d.decide(copy, cands, c));
    CHECK(snapshot(p, d.decision()) == want);
    must_ok(d.decide(assigned, cands, c));
    CHECK(snapshot(p, d.decision()) == want);
    must_ok(d.decide(original, cands, c));
    CHECK(snapshot(p, d.decision()) != want);
    // And the other way: the copy changed, the original restored, compared again.
    h.fill(original, call);
    must_ok(copy.clear(h.reminder));
    must_ok(d.decide(original, cands, c));
    CHECK(snapshot(p, d.decision()) == want);
    Blackboard moved(std::move(original));
    must_ok(d.decide(moved, cands, c));
    CHECK(snapshot(p, d.decision()) == want);
}

}  // namespace ethos::api_test
