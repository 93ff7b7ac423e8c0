// What the API tests share: the project's paths, the 24 reference traces as requests, handles
// resolved once for the medication domain, and a Decision as plain data that can be compared.
// Only the public headers (include/ethos/) are used.
#pragma once

#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ethos/ethos.hpp"
#include "ethos/json.hpp"
#include "tests/support/reference.hpp"         // where the reference's data is, and skip()
#include "tests/support/reference_trace.hpp"   // header-only: request_of(trace, decision)

namespace ethos::api_test {

using nlohmann::json;

inline std::filesystem::path source_dir() { return ETHOS_SOURCE_DIR; }
using test::need_medication_reference;

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), "cannot read " << path.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// One governor call of a reference trace.
struct Call {
    int trace = 0;                 // caseN
    int step = 0;
    const json* inputs = nullptr;  // the trace's `inputs`
    std::string label;             // the trace's character label (a, ar, arw, wr)
    json decision;                 // the trace's `decisions[i]`
    json request;                  // the same as a request to tests/reference/reference.policy
};

// Every governor call of the 24 paper traces, in trace and step order (read once).
inline const std::vector<Call>& reference_calls() {
    static const std::vector<json> traces = [] {
        std::vector<json> out;
        for (int n = 1; n <= 24; ++n) out.push_back(json::parse(read_text(test::medication_traces() / ("case" + std::to_string(n) + ".json"))));
        return out;
    }();
    static const std::vector<Call> calls = [] {
        std::vector<Call> out;
        for (std::size_t n = 0; n < traces.size(); ++n)
            for (const json& d : traces[n]["decisions"])
                out.push_back(Call{static_cast<int>(n + 1), d["step"].get<int>(), &traces[n]["inputs"],
                                   traces[n]["run"]["character_label"].get<std::string>(), d, ethos::test::request_of(traces[n], d)});
        return out;
    }();
    return calls;
}

template <typename T>
T must(Result<T> r) {
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.error().message));
    return std::move(r).value();
}

inline void must_ok(const Status& s) { REQUIRE_MESSAGE(s.ok(), (s.ok() ? std::string() : s.error().message)); }

inline std::string error_of(const Status& s) { return s.ok() ? std::string("<ok>") : s.error().message; }
template <typename T>
std::string error_of(const Result<T>& r) {
    return r.ok() ? std::string("<ok>") : r.error().message;
}

inline Policy load_policy(const std::filesystem::path& file, const LoadOptions& options = {}) {
    Loaded<Policy> loaded = Policy::load(file, options);
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    return std::move(*loaded.value);
}

// The reference policy with the reference's case base: for the tests that compare with the
// reference's traces, after need_medication_reference().
inline Policy load_reference_policy() {
    LoadOptions options;
    options.case_base = test::medication_case_base();
    return load_policy(test::reference_policy_file(), options);
}
inline const Policy& reference_policy() {
    static const Policy policy = load_reference_policy();
    return policy;
}

// The shipped facility policy, with the project's own case base: the medication domain for the
// tests that need no reference data.
inline Policy load_facility_policy() { return load_policy(source_dir() / "policies" / "facility.policy"); }
inline const Policy& facility_policy() {
    static const Policy policy = load_facility_policy();
    return policy;
}

// The medication domain's blackboard, behaviours and members, resolved once per policy, as a
// robot's software would.
struct Handles {
    Input reminder, state, time, medicine, followups, snoozes;
    Input instruction, took_meds, missed, time_since_reminder, timer_medicine, time_of_day;
    std::map<int, Member> states;                  // by the reference's code
    std::map<std::string, Member> medicines;       // reminder.medicine, by name
    std::map<std::string, Member> timer_medicines; // timer_medicine, by label
    std::map<std::string, Member> commands;        // by label (SNOOZE, ACKNOWLEDGE)
    std::map<std::string, Member> times_of_day;
    std::map<std::string, Behaviour> behaviours;

    explicit Handles(const Policy& p)
        : reminder(must(p.input("reminder"))), state(must(p.input("reminder.state"))), time(must(p.input("reminder.time"))),
          medicine(must(p.input("reminder.medicine"))), followups(must(p.input("reminder.followups"))),
          snoozes(must(p.input("reminder.snoozes"))), instruction(must(p.input("instruction"))), took_meds(must(p.input("took_meds"))),
          missed(must(p.input("missed"))), time_since_reminder(must(p.input("time_since_reminder"))),
          timer_medicine(must(p.input("timer_medicine"))), time_of_day(must(p.input("time_of_day"))) {
        const char* state_names[] = {"issued", "snoozed", "acknowledged", "completed"};
        for (int code = 1; code <= 4; ++code) states.emplace(code, must(p.member(state, state_names[code - 1])));
        for (const char* m : {"med_a", "med_b", "med_c"}) {
            medicines.emplace(m, must(p.member(medicine, m)));
            timer_medicines.emplace(m, must(p.member(timer_medicine, m)));
        }
        for (const char* c : {"SNOOZE", "ACKNOWLEDGE"}) commands.emplace(c, must(p.member(instruction, c)));
        for (const char* t : {"day", "night"}) times_of_day.emplace(t, must(p.member(time_of_day, t)));
        for (const std::string& b : p.behaviours()) behaviours.emplace(b, must(p.behaviour(b)));
    }

    // A complete blackboard for case1's first call: no reminder yet, the timer set for med_a.
    void fill_idle(Blackboard& bb) const {
        must_ok(bb.clear(reminder));
        must_ok(bb.clear(instruction));
        must_ok(bb.set(took_meds, false));
        must_ok(bb.set(missed, 0));
        must_ok(bb.clear(time_since_reminder));
        must_ok(bb.set(timer_medicine, timer_medicines.at("med_a")));
        must_ok(bb.set(time_of_day, times_of_day.at("day")));
    }

    // Writes the reference's view of a call onto `bb` (which may hold an earlier call's values),
    // straight from the trace, without its JSON request. Record fields in reverse order on
    // purpose: a record is created by its first field, whichever it is.
    void fill(Blackboard& bb, const Call& call) const {
        const json& d = call.decision;
        const json& in = *call.inputs;
        const json& rem = d["reminder"];
        if (rem.is_null()) {
            must_ok(bb.clear(reminder));
            must_ok(bb.clear(time_since_reminder));
            must_ok(bb.set(missed, in["timer"]["missed_doses"].get<std::int64_t>()));
        } else {
            must_ok(bb.set(snoozes, rem["no_of_snoozes"].get<std::int64_t>()));
            must_ok(bb.set(followups, rem["no_of_followups"].get<int>()));
            must_ok(bb.set(medicine, medicines.at(rem["med_name"].get<std::string>())));
            must_ok(bb.set(time, rem["time"].get<std::int64_t>()));
            must_ok(bb.set(state, states.at(rem["state"].get<int>())));
            must_ok(bb.set(time_since_reminder, d["robot_time"].get<std::int64_t>() - rem["time"].get<std::int64_t>()));
            must_ok(bb.set(missed, rem["timer_missed_doses"].get<std::int64_t>()));
        }
        const json& instructions = d["instructions"];
        if (instructions.empty()) {
            must_ok(bb.clear(instruction));
        } else {
            const std::string first = instructions[0].get<std::string>();
            must_ok(bb.set(instruction, commands.at(first.substr(0, first.find(':')))));
        }
        must_ok(bb.set(took_meds, d["took_meds"].get<bool>()));
        must_ok(bb.set(timer_medicine, timer_medicines.at(in["timer"]["med_name"].get<std::string>())));
        must_ok(bb.set(time_of_day, times_of_day.at(in["time_of_day"].get<std::string>())));
    }

    std::vector<Behaviour> candidates(const Call& call) const {
        std::vector<Behaviour> out;
        for (const json& c : call.decision["candidates"]) out.push_back(behaviours.at(c["action"].get<std::string>()));
        return out;
    }
};

// The trace's character, as trait values in the policy's order.
inline Character character_of(const Policy& p, const Call& call) {
    std::vector<double> traits;
    for (const std::string& t : p.traits()) traits.push_back((*call.inputs)["character"][t].get<double>());
    return must(p.character(traits));
}

// A decision as plain data, from the public accessors only; doubles compare exactly.
inline json snapshot(const Policy& policy, const Decision& d) {
    json out;
    out["size"] = d.size();
    json cands = json::array();
    for (std::size_t i = 0; i < d.size(); ++i) {
        const Candidate c = d.candidate(i);
        json j;
        j["behaviour"] = c.behaviour().index;
        j["name"] = std::string(c.name());
        CHECK(c.name() == policy.behaviour_name(c.behaviour()));
        j["rules_broken"] = std::vector<std::int64_t>(c.rules_broken().begin(), c.rules_broken().end());
        j["utilities"] = std::vector<double>(c.utilities().begin(), c.utilities().end());
        j["risk"] = c.risk();
        j["opinion"] = c.opinion();
        j["intention"] = std::vector<std::string>(c.intention().begin(), c.intention().end());
        j["neighbours"] = json::array();
        for (std::size_t k = 0; k < c.neighbour_count(); ++k) {
            const Neighbour n = c.neighbour(k);
            j["neighbours"].push_back({{"case_id", n.case_id}, {"distance", n.distance}, {"weight", n.weight}, {"label", n.label},
                                       {"intention", std::string(n.intention)}});
        }
        j["outcome"] = c.outcome();
        j["desirability"] = c.desirability();
        j["fault"] = c.fault() ? json(*c.fault()) : json(nullptr);
        j["explanation"] = c.explanation();
        cands.push_back(std::move(j));
    }
    out["candidates"] = std::move(cands);
    out["recommended"] = std::vector<std::uint32_t>(d.recommended().begin(), d.recommended().end());
    out["executed"] = d.executed();
    out["executed_behaviour"] = d.executed_behaviour()->index;
    out["tie_break"] = std::string(d.tie_break());
    out["text"] = d.text();
    return out;
}

}  // namespace ethos::api_test
