// Handles resolved from names, and what the Blackboard and the Decider refuse, with the sentences
// they refuse it with.
#include <limits>

#include "support.hpp"

namespace ethos::api_test {
namespace {

void fill_idle(const Policy& p, Blackboard& bb) { Handles(p).fill_idle(bb); }

}  // namespace

TEST_CASE("api: input handles for inputs and record fields") {
    const Policy& p = facility_policy();
    const Input reminder = must(p.input("reminder"));
    CHECK(reminder.type == Input::Type::record);
    CHECK(reminder.optional);
    CHECK(reminder.input == 0);
    CHECK(reminder.leaf == 0);
    CHECK(reminder.leaves == 5);   // state, time, medicine, followups, snoozes
    CHECK(reminder.depth == 0);
    CHECK(reminder.enumeration == Input::none);

    const Input state = must(p.input("reminder.state"));
    CHECK(state.type == Input::Type::enumeration);
    CHECK_FALSE(state.optional);
    CHECK(state.input == 0);
    CHECK(state.leaf == 0);
    CHECK(state.leaves == 1);
    CHECK(state.depth == 1);
    CHECK(state.path[0] == 0);
    CHECK(state.enumeration != Input::none);

    const Input snoozes = must(p.input("reminder.snoozes"));
    CHECK(snoozes.type == Input::Type::integer);
    CHECK(snoozes.leaf == 4);
    CHECK(snoozes.path[0] == 4);

    const Input instruction = must(p.input("instruction"));
    CHECK(instruction.type == Input::Type::enumeration);
    CHECK(instruction.optional);
    CHECK(instruction.input == 1);
    CHECK(instruction.leaf == 5);   // after the reminder's five leaves

    const Input took_meds = must(p.input("took_meds"));
    CHECK(took_meds.type == Input::Type::boolean);
    CHECK_FALSE(took_meds.optional);
    const Input missed = must(p.input("missed"));
    CHECK(missed.type == Input::Type::integer);
    CHECK(must(p.input("time_since_reminder")).optional);
    CHECK(must(p.input("time_of_day")).input == 6);

    // Medicine is one enumeration, wherever it is used.
    CHECK(must(p.input("reminder.medicine")).enumeration == must(p.input("timer_medicine")).enumeration);
}

TEST_CASE("api: unknown inputs and fields are refused with what the policy has") {
    const Policy& p = facility_policy();
    CHECK(error_of(p.input("remnder")) ==
          "the policy has no input `remnder`; its inputs are reminder, instruction, took_meds, missed, time_since_reminder, "
          "timer_medicine, time_of_day");
    CHECK(error_of(p.input("reminder.stat")) ==
          "`reminder` is a Reminder, which has no field `stat`; its fields are state, time, medicine, followups, snoozes");
    CHECK(error_of(p.input("reminder.state.code")) == "`reminder.state` is a ReminderState, which has no fields (no `code`)");
    CHECK(error_of(p.input("took_meds.x")) == "`took_meds` is a bool, which has no fields (no `x`)");
    CHECK(error_of(p.input("")) ==
          "the policy has no input with an empty name; its inputs are reminder, instruction, took_meds, missed, time_since_reminder, "
          "timer_medicine, time_of_day");
}

TEST_CASE("api: members by name or label, behaviours and characters, and the alternatives when unknown") {
    const Policy& p = facility_policy();
    const Input instruction = must(p.input("instruction"));
    const Member snooze = must(p.member(instruction, "snooze"));
    const Member by_label = must(p.member(instruction, "SNOOZE"));
    CHECK(snooze.enumeration == by_label.enumeration);
    CHECK(snooze.index == by_label.index);
    CHECK(snooze.index == 0);
    CHECK(must(p.member(instruction, "ACKNOWLEDGE")).index == 1);
    CHECK(must(p.member(must(p.input("reminder.medicine")), "med_c")).index == 2);
    CHECK(must(p.member(must(p.input("reminder.state")), "completed")).index == 3);

    CHECK(error_of(p.member(instruction, "SNOOZ")) == "Command has no member `SNOOZ`; its members are snooze, acknowledge");
    CHECK(error_of(p.member(must(p.input("reminder.state")), "done")) ==
          "ReminderState has no member `done`; its members are issued, snoozed, acknowledged, completed");
    CHECK(error_of(p.member(must(p.input("took_meds")), "yes")) == "`took_meds` is a bool, not an enumeration");
    CHECK(error_of(p.member(must(p.input("missed")), "two")) == "`missed` is an int, not an enumeration");

    CHECK(must(p.behaviour("remind_medication")).index == 0);
    CHECK(must(p.behaviour("record_and_call_careworker")).index == 5);
    CHECK(error_of(p.behaviour("call")) ==
          "the policy has no behaviour `call`; its behaviours are remind_medication, snooze, acknowledge, followup, record, "
          "record_and_call_careworker");

    CHECK(must(p.character("wr")).name == "wr");
    CHECK(error_of(p.character("rw")) == "there is no character `rw`; the policy has a, ar, arw, wr");
    const std::vector<double> custom{1, 2, 3};
    const Character c = must(p.character(custom));
    CHECK(c.name == "custom");
    CHECK(c.traits == custom);
    const std::vector<double> two{1, 2};
    CHECK(error_of(p.character(two)) == "a character of this policy has 3 traits (wellbeing, autonomy, risk_propensity), not 2");
    const std::vector<double> high{1, 11, 3};
    CHECK(error_of(p.character(high)) == "trait `autonomy`: 11 is outside its range [0, 10]");
}

// A record input is not an enumeration: the sentence must name the record input, not its first
// field (which *is* an enumeration).
TEST_CASE("api: member() on a record input names that input") {
    const Policy& p = facility_policy();
    CHECK(error_of(p.member(must(p.input("reminder")), "issued")) == "`reminder` is a Reminder?, not an enumeration");
}

TEST_CASE("api: the Blackboard refuses values of the wrong type, and remembers it") {
    const Policy& p = facility_policy();
    const Handles h(p);
    Blackboard bb(p);
    CHECK(error_of(bb.complete()) == "blackboard.took_meds: no value was set (expected bool)");
    fill_idle(p, bb);
    must_ok(bb.complete());

    CHECK(error_of(bb.set(h.took_meds, 3)) == "blackboard.took_meds: expected a bool, got the integer 3");
    CHECK(error_of(bb.complete()) == "blackboard.took_meds: its last value was refused (expected bool)");
    must_ok(bb.set(h.took_meds, true));
    must_ok(bb.complete());

    CHECK(error_of(bb.set(h.missed, 1.5)) == "blackboard.missed: expected an int, got the number 1.5");
    CHECK(error_of(bb.set(h.missed, "two")) == "blackboard.missed: expected an int, got the string \"two\"");
    CHECK(error_of(bb.set(h.missed, h.commands.at("SNOOZE"))) == "blackboard.missed: expected an int, got `snooze`, a member of Command");
    CHECK(error_of(bb.complete()) == "blackboard.missed: its last value was refused (expected int)");
    must_ok(bb.set(h.missed, 2));

    CHECK(error_of(bb.set(h.timer_medicine, h.commands.at("SNOOZE"))) ==
          "blackboard.timer_medicine: expected a Medicine, got `snooze`, a member of Command");
    CHECK(error_of(bb.set(h.reminder, 3)) == "blackboard.reminder: expected a Reminder (set its fields), got the integer 3");
    CHECK(error_of(bb.set(h.state, true)) == "blackboard.reminder.state: expected a ReminderState, got true");
    CHECK(error_of(bb.complete()) == "blackboard.reminder.state: its last value was refused (expected ReminderState)");
    must_ok(bb.clear(h.reminder));   // none again: nothing of it is left refused
    CHECK(error_of(bb.complete()) == "blackboard.timer_medicine: its last value was refused (expected Medicine)");
    must_ok(bb.set(h.timer_medicine, h.timer_medicines.at("med_b")));
    must_ok(bb.complete());

    // A number input accepts an integer, an int input no non-finite number.
    const std::vector<double> numbers{1.0};
    CHECK(error_of(bb.set(h.missed, numbers)) == "blackboard.missed: expected an int, got a list of numbers");
}

TEST_CASE("api: clear() is only for optional inputs, and a record is created by its first field") {
    const Policy& p = facility_policy();
    const Handles h(p);
    Blackboard bb(p);
    fill_idle(p, bb);
    CHECK(error_of(bb.clear(h.took_meds)) == "blackboard.took_meds: it is not optional: expected a bool, got none");
    CHECK(error_of(bb.complete()) == "blackboard.took_meds: its last value was refused (expected bool)");
    must_ok(bb.set(h.took_meds, false));
    CHECK(error_of(bb.clear(h.state)) == "blackboard.reminder.state: it is not optional: expected an enumeration member, got none");
    must_ok(bb.clear(h.reminder));
    must_ok(bb.complete());

    // Setting one field of a reminder that was none makes a reminder whose other fields are unset.
    must_ok(bb.set(h.followups, 1));
    CHECK(error_of(bb.complete()) == "blackboard.reminder.state: no value was set (expected ReminderState)");
    must_ok(bb.set(h.state, h.states.at(1)));
    CHECK(error_of(bb.complete()) == "blackboard.reminder.time: no value was set (expected int)");
    must_ok(bb.set(h.time, 1));
    must_ok(bb.set(h.medicine, h.medicines.at("med_a")));
    CHECK(error_of(bb.complete()) == "blackboard.reminder.snoozes: no value was set (expected int)");
    must_ok(bb.set(h.snoozes, 0));
    must_ok(bb.complete());
    // Cleared and set again, the reminder starts over: its old fields are gone.
    must_ok(bb.clear(h.reminder));
    must_ok(bb.set(h.snoozes, 0));
    CHECK(error_of(bb.complete()) == "blackboard.reminder.state: no value was set (expected ReminderState)");
}

TEST_CASE("api: Decider::decide refuses an incomplete blackboard, no candidate, a foreign blackboard or character") {
    const Policy& p = facility_policy();
    const Handles h(p);
    Decider d(p);
    const std::vector<Behaviour> remind{h.behaviours.at("remind_medication")};
    const Character arw = must(p.character("arw"));

    Blackboard incomplete(p);
    must_ok(incomplete.set(h.took_meds, false));
    CHECK(error_of(d.decide(incomplete, remind, arw)) == "blackboard.missed: no value was set (expected int)");

    Blackboard bb(p);
    fill_idle(p, bb);
    CHECK(error_of(d.decide(bb, {}, arw)) == "candidates: expected at least one behaviour, in the robot's order");

    const Character wrong{"odd", {1, 2}};
    CHECK(error_of(d.decide(bb, remind, wrong)) == "character `odd`: it has 2 traits; this policy's characters have 3");
    const std::vector<Behaviour> unknown{h.behaviours.at("snooze"), Behaviour{42}};
    CHECK(error_of(d.decide(bb, unknown, arw)) == "candidates[1]: behaviour 42 is not one of this policy's 6");

    // A blackboard of another policy (even one loaded from the same file) is refused.
    const Policy other = load_facility_policy();
    Blackboard foreign(other);
    fill_idle(other, foreign);
    must_ok(foreign.complete());
    CHECK(error_of(d.decide(foreign, remind, arw)) == "the blackboard was made for another policy");

    // A refused decision decides nothing: the last decision stays.
    must_ok(d.decide(bb, remind, arw));
    const json before = snapshot(p, d.decision());
    REQUIRE(d.decision().size() == 1);
    CHECK(d.decision().candidate(0).name() == "remind_medication");
    CHECK(error_of(d.decide(bb, unknown, arw)) == "candidates[1]: behaviour 42 is not one of this policy's 6");
    CHECK(error_of(d.decide(incomplete, remind, arw)) == "blackboard.missed: no value was set (expected int)");
    CHECK(snapshot(p, d.decision()) == before);
    // And the decider still decides.
    const std::vector<Behaviour> two{h.behaviours.at("remind_medication"), h.behaviours.at("snooze")};
    must_ok(d.decide(bb, two, arw));
    CHECK(d.decision().size() == 2);
}

TEST_CASE("api: read_request names the JSON path of what is wrong") {
    const Policy& p = facility_policy();
    const json good = json::parse(R"({"character": "arw", "candidates": ["remind_medication"],
        "blackboard": {"reminder": null, "instruction": null, "took_meds": false, "missed": 0,
                       "time_since_reminder": null, "timer_medicine": "med_a", "time_of_day": "day"}})");
    Request r = must(read_request(p, good));
    must_ok(r.blackboard.complete());
    CHECK(r.character.name == "arw");
    CHECK(must(read_request(p, good, "wr")).character.traits == must(p.character("wr")).traits);
    json bad = good;
    bad["blackboard"]["missed"] = "two";
    const std::string e = error_of(read_request(p, bad));
    CHECK_MESSAGE(e.find("blackboard.missed") != std::string::npos, e);
    // Text goes to parse_request; a syntax error is not valid JSON.
    const std::string syntax = error_of(parse_request(p, "{\"character\": "));
    CHECK_MESSAGE(syntax.rfind("not valid JSON: ", 0) == 0, syntax);
    CHECK(parse_request(p, good.dump()).ok());
    // A JSON value that is not an object (here a string) is no request.
    CHECK(error_of(read_request(p, json("{}"))) == "expected a JSON object with \"character\", \"candidates\" and \"blackboard\"");
}

}  // namespace ethos::api_test

namespace ethos::api_test {

// Handles carry the policy that resolved them: one from another load of the same file (same
// indices) would otherwise write into this blackboard's inputs unnoticed.
TEST_CASE("api: a handle or member resolved by another policy is refused") {
    const Policy& p = facility_policy();
    const Policy other = load_facility_policy();
    Blackboard bb(p);
    const Input missed_there = must(other.input("missed"));
    CHECK(error_of(bb.set(missed_there, std::int64_t{2})) == "blackboard: the input handle was resolved by another policy (or by none)");
    CHECK(error_of(bb.set(Input{}, std::int64_t{2})) == "blackboard: the input handle was resolved by another policy (or by none)");
    const Input timer = must(p.input("timer_medicine"));
    const Member med_a_there = must(other.member(must(other.input("timer_medicine")), "med_a"));
    CHECK(error_of(bb.set(timer, med_a_there)) == "blackboard.timer_medicine: the member was resolved by another policy (or by none)");
    CHECK(error_of(p.member(missed_there, "med_a")) == "the input handle was resolved by another policy (or by none)");
    must_ok(bb.set(timer, must(p.member(timer, "med_a"))));
}

}  // namespace ethos::api_test

namespace ethos::api_test {

// `input hour: int in [0, 23]`: a value outside the declared range is refused, by the Blackboard
// and by read_request, at both ends.
TEST_CASE("api: a value outside its input's declared range is refused, by the Blackboard and by read_request") {
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "decide" / "door.policy");
    REQUIRE_MESSAGE(loaded, loaded.text());
    const Policy& p = *loaded.value;
    const Input hour = must(p.input("hour"));
    Blackboard bb(p);
    must_ok(bb.set(hour, std::int64_t{0}));
    must_ok(bb.set(hour, std::int64_t{23}));
    CHECK(error_of(bb.set(hour, std::int64_t{24})) == "blackboard.hour: 24 is outside its range [0, 23]");
    CHECK(error_of(bb.set(hour, std::int64_t{-1})) == "blackboard.hour: -1 is outside its range [0, 23]");

    json request = json::parse(R"({"character": "careful", "candidates": ["open_door"],
        "blackboard": {"visitor": "stranger", "hour": 23, "asked_to_open": true}})");
    must(read_request(p, request));
    request["blackboard"]["hour"] = 24;
    CHECK(error_of(read_request(p, request)) == "blackboard.hour: 24 is outside its range [0, 23]");
    request["blackboard"]["hour"] = 7.0;   // an integer, as in JSON Schema
    must(read_request(p, request));
    request["blackboard"]["hour"] = 7.5;
    CHECK(error_of(read_request(p, request)) == "blackboard.hour: expected an integer, got 7.5");
}

// Past 2^53 a double rounds: an int's range is held exactly by every way in.
TEST_CASE("api: an int's range is held exactly past 2^53, by the Blackboard and by read_request") {
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "int_range_exact.policy");
    REQUIRE_MESSAGE(loaded, loaded.text());
    const Policy& p = *loaded.value;
    const Input n = must(p.input("n")), top = must(p.input("top"));
    Blackboard bb(p);
    must_ok(bb.set(n, std::int64_t{9007199254740992}));
    CHECK(error_of(bb.set(n, std::int64_t{9007199254740993})) ==
          "blackboard.n: 9007199254740993 is outside its range [0, 9007199254740992]");
    must_ok(bb.set(top, std::numeric_limits<std::int64_t>::max()));
    must_ok(bb.set(top, std::int64_t{9223372036854775806}));
    CHECK(error_of(bb.set(top, std::int64_t{9223372036854775805})) ==
          "blackboard.top: 9223372036854775805 is outside its range [9223372036854775806, 9223372036854775807]");
    json request = json::parse(R"({"character": "middling", "candidates": ["act"],
        "blackboard": {"n": 9007199254740993, "top": 9223372036854775807}})");
    CHECK(error_of(read_request(p, request)) == "blackboard.n: 9007199254740993 is outside its range [0, 9007199254740992]");
    request["blackboard"]["n"] = 9007199254740992;
    must(read_request(p, request));
}

}  // namespace ethos::api_test
