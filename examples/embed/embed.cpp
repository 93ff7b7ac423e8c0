// A robot-side program: one decision of the facility policy, the paper's case 1 at step 19
// (docs/api.md). `embed POLICY`, e.g. `embed /usr/local/share/ethos/policies/facility.policy`, or
// `embed PROJECT`, a folder with an ethos.toml (`ethos init st-anne`; `embed st-anne`): its policy,
// loaded as the CLI loads it, with the shipped data found at run time (ETHOS_DATA_DIR, then
// XDG_DATA_DIRS).
#include <ethos/ethos.hpp>
#include <ethos/project.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>

template <typename T>
T need(ethos::Result<T> r) {   // stop on an Error: its message is a whole sentence
    if (!r) { std::cerr << r.error().message << '\n'; std::exit(2); }
    return std::move(r).value();
}
void need(ethos::Status s) { if (!s) { std::cerr << s.error().message << '\n'; std::exit(2); } }

int main(int argc, char** argv) {
    if (argc != 2) { std::cerr << "usage: embed POLICY|PROJECT\n"; return 2; }
    const std::filesystem::path project_file = std::filesystem::path(argv[1]) / ethos::Project::file_name;
    ethos::Loaded<ethos::Policy> loaded;
    if (std::filesystem::exists(project_file)) {
        ethos::Loaded<ethos::Project> project = ethos::Project::load(project_file);
        if (!project) { std::cerr << project.text(); return 2; }
        loaded = project.value->load_policy();               // its import path, then the shipped data
    } else {
        loaded = ethos::Policy::load(argv[1]);
    }
    if (!loaded) { std::cerr << loaded.text(); return 2; }   // every problem, as `ethos check` prints it
    const ethos::Policy policy = *loaded.value;              // a copy shares the compiled policy

    // Once, at start-up: handles instead of names.
    auto in = [&](const char* path) { return need(policy.input(path)); };
    const ethos::Input state = in("reminder.state"), changed = in("reminder.time"), medicine = in("reminder.medicine"),
                       followups = in("reminder.followups"), snoozes = in("reminder.snoozes"), instruction = in("instruction"),
                       took_meds = in("took_meds"), missed = in("missed"), since = in("time_since_reminder"),
                       timer = in("timer_medicine"), time_of_day = in("time_of_day");
    const ethos::Member issued = need(policy.member(state, "issued")), med_a = need(policy.member(medicine, "med_a")),
                        snooze_request = need(policy.member(instruction, "snooze")), day = need(policy.member(time_of_day, "day"));
    const ethos::Behaviour candidates[] = {need(policy.behaviour("record")), need(policy.behaviour("record_and_call_careworker")),
                                           need(policy.behaviour("snooze"))};
    const ethos::Character arw = need(policy.character("arw"));
    ethos::Decider decider(policy);                          // one per thread, kept and reused

    // At each decision: what the robot knows. Here the paper's case 1 at step 19: the resident
    // asks a third time to snooze the reminder of a low-impact medicine.
    ethos::Blackboard bb(policy);
    need(bb.set(state, issued)); need(bb.set(changed, 17)); need(bb.set(medicine, med_a));
    need(bb.set(followups, 4)); need(bb.set(snoozes, 2)); need(bb.set(instruction, snooze_request));
    need(bb.set(took_meds, false)); need(bb.set(missed, 0)); need(bb.set(since, 1));
    need(bb.set(timer, med_a)); need(bb.set(time_of_day, day));

    need(decider.decide(bb, candidates, arw));
    const ethos::Decision& decision = decider.decision();    // valid until the next decide
    const ethos::Candidate executed = decision.candidate(decision.executed());
    std::cout << executed.name() << ": " << executed.explanation() << '\n';   // rendered now, on request
    if (auto fault = executed.fault()) std::cout << "(decided from the rules alone: " << *fault << ")\n";
}
