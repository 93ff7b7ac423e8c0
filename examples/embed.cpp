// One decision of the facility policy (docs/api.md). Run from the repository's root.
#include <ethos/ethos.hpp>

#include <cstdlib>
#include <iostream>

template <typename T>
T need(ethos::Result<T> r) {   // stop on an Error: its message is a whole sentence
    if (!r) { std::cerr << r.error().message << '\n'; std::exit(2); }
    return std::move(r).value();
}
void need(ethos::Status s) { if (!s) { std::cerr << s.error().message << '\n'; std::exit(2); } }

int main() {
    ethos::Loaded<ethos::Policy> loaded = ethos::Policy::load("policies/facility.policy");
    if (!loaded) { std::cerr << loaded.text(); return 2; }   // every problem, as `ethos check` prints it
    const ethos::Policy policy = *loaded.value;              // a copy shares the compiled policy

    // Once, at start-up: handles instead of names.
    auto in = [&](const char* path) { return need(policy.input(path)); };
    const ethos::Input state = in("reminder.state"), changed = in("reminder.time"), medicine = in("reminder.medicine"),
                       followups = in("reminder.followups"), snoozes = in("reminder.snoozes"), took_meds = in("took_meds"),
                       missed = in("missed"), since = in("time_since_reminder"), timer = in("timer_medicine"),
                       time_of_day = in("time_of_day");
    const ethos::Member acknowledged = need(policy.member(state, "acknowledged")),
                        med_b = need(policy.member(medicine, "med_b")), day = need(policy.member(time_of_day, "day"));
    const ethos::Behaviour candidates[] = {need(policy.behaviour("followup")), need(policy.behaviour("record")),
                                           need(policy.behaviour("record_and_call_careworker"))};
    const ethos::Character arw = need(policy.character("arw"));
    ethos::Decider decider(policy);                          // one per thread, kept and reused

    // At each decision: what the robot knows. `instruction` (optional) stays none.
    ethos::Blackboard bb(policy);
    need(bb.set(state, acknowledged)); need(bb.set(changed, 5)); need(bb.set(medicine, med_b));
    need(bb.set(followups, 0)); need(bb.set(snoozes, 0)); need(bb.set(took_meds, false));
    need(bb.set(missed, 2)); need(bb.set(since, 3)); need(bb.set(timer, med_b)); need(bb.set(time_of_day, day));

    need(decider.decide(bb, candidates, arw));
    const ethos::Decision& decision = decider.decision();    // valid until the next decide
    const ethos::Candidate executed = decision.candidate(decision.executed());
    std::cout << executed.name() << ": " << executed.explanation() << '\n';   // rendered now, on request
    if (auto fault = executed.fault()) std::cout << "(decided from the rules alone: " << *fault << ")\n";
}
