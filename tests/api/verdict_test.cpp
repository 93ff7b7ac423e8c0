// A verdict's own fields reach the public API's Candidate, typed and in the record's order, and a
// number desirability and a stated tie-break decide (tests/governor/verdict.policy works them out).
#include "support.hpp"

namespace ethos::api_test {
namespace {

Policy verdict_policy(const char* governor) {
    LoadOptions o;
    o.governor = governor;
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "verdict.policy", o);
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    return std::move(*loaded.value);
}

const Decision& decide(Decider& d, const Policy& p, std::int64_t dryness, const std::vector<std::string>& names) {
    Blackboard b(p);
    REQUIRE(b.set(p.input("dryness").value(), dryness).ok());
    std::vector<Behaviour> candidates;
    for (const std::string& n : names) candidates.push_back(p.behaviour(n).value());
    const Status s = d.decide(b, candidates, p.character("usual").value());
    REQUIRE_MESSAGE(s.ok(), s.error().message);
    return d.decision();
}

}  // namespace

TEST_CASE("api: Candidate::verdict gives the verdict's other fields, typed, in the record's order") {
    const Policy p = verdict_policy("gardener");
    Decider d(p);
    const Decision& dry = decide(d, p, 5, {"water", "shade", "wait"});
    const std::vector<Field> water = dry.candidate(0).verdict();
    REQUIRE(water.size() == 4);
    CHECK(water[0].name == "lowest");
    CHECK(water[0].value.type == FieldValue::Type::number);
    CHECK(water[0].value.number == -0.25);
    CHECK(water[1].name == "first_rule");
    CHECK(water[1].value.type == FieldValue::Type::none);   // no rule broken: none
    CHECK(water[2].name == "clean");
    CHECK(water[2].value.type == FieldValue::Type::boolean);
    CHECK(water[2].value.boolean);
    CHECK(water[3].name == "note");
    CHECK(water[3].value.type == FieldValue::Type::string);
    CHECK(water[3].value.text == "grows");
    // A number desirability: only shade's 0.75 is the highest.
    CHECK(dry.candidate(0).desirability_value() == 0.5);
    CHECK(dry.candidate(0).desirability() == 1);
    CHECK(dry.candidate(1).desirability_value() == 0.75);
    CHECK(dry.candidate(2).desirability_value() == 0.0);
    CHECK(dry.candidate(2).desirability() == 0);
    CHECK(std::vector<std::uint32_t>(dry.recommended().begin(), dry.recommended().end()) == std::vector<std::uint32_t>{1});
    CHECK(dry.executed() == 1);

    const Decision& wet = decide(d, p, 1, {"water", "shade", "wait"});
    const std::vector<Field> forbidden = wet.candidate(0).verdict();
    REQUIRE(forbidden.size() == 4);
    CHECK(forbidden[1].value.type == FieldValue::Type::integer);
    CHECK(forbidden[1].value.integer == 1);
    CHECK_FALSE(forbidden[2].value.boolean);
    CHECK(forbidden[3].value.text == "wet soil");
    CHECK(wet.candidate(0).outcome() == "forbidden");
}

TEST_CASE("api: a stated tie-break picks among the recommended, and one that picks none falls back to the first") {
    const Policy p = verdict_policy("gardener");
    Decider d(p);
    const Decision& tie = decide(d, p, 5, {"water", "mulch", "shade", "wait"});
    CHECK(std::vector<std::uint32_t>(tie.recommended().begin(), tie.recommended().end()) == std::vector<std::uint32_t>{1, 2});
    CHECK(tie.executed() == 2);   // shade: effort 1, below mulch's 3
    CHECK(tie.tie_break() == "stated");

    const Policy careless = verdict_policy("careless");
    Decider c(careless);
    const Decision& fallback = decide(c, careless, 5, {"water", "mulch", "shade", "wait"});
    CHECK(fallback.executed() == 1);   // mulch, the first recommended: water is not recommended
    CHECK(fallback.tie_break() == "stated");
    CHECK(fallback.text().find("the first recommended, as the tie-break failed: the governor's tie-break `tie_break` gave `water`") != std::string::npos);
}

TEST_CASE("api: Candidate::utility is none for an absent value, and utilities() holds what it held for plain ones") {
    // tests/governor/absent.policy: the value `visitor` is none without a visitor.
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "absent.policy");
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    const Policy& p = *loaded.value;
    Decider d(p);
    auto decide_with = [&](bool present) -> const Decision& {
        Blackboard b(p);
        REQUIRE(b.set(p.input("visitor_present").value(), present).ok());
        std::vector<Behaviour> candidates;
        for (const char* n : {"play_music", "stay_quiet", "greet"}) candidates.push_back(p.behaviour(n).value());
        const Status s = d.decide(b, candidates, p.character("usual").value());
        REQUIRE_MESSAGE(s.ok(), s.error().message);
        return d.decision();
    };
    const Decision& alone = decide_with(false);
    CHECK(alone.candidate(0).utility(0) == std::optional<double>(0.4));
    CHECK_FALSE(alone.candidate(0).utility(1).has_value());
    REQUIRE(alone.candidate(0).utilities().size() == 2);
    CHECK(alone.candidate(0).utilities()[0] == 0.4);
    CHECK(alone.executed() == 0);   // play_music: no visitor to harm
    const Decision& visited = decide_with(true);
    CHECK(visited.candidate(0).utility(1) == std::optional<double>(-0.7));
    CHECK(visited.candidate(0).utilities()[1] == -0.7);
    CHECK(visited.executed() == 1);   // stay_quiet: play_music harms the visitor
    CHECK(visited.candidate(0).outcome() == "harms");
}

TEST_CASE("api: Decider::set_seed seeds a drawing tie-break, as CPython's random.seed, and refuses what is not an integer") {
    // tests/governor/draw.policy: close_window and wait tie; `choice(recommended)` draws. Its header
    // gives python3's choices: close_window for seed 1, wait for seed 5.
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "draw.policy");
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    const Policy& p = *loaded.value;
    Decider d(p);
    auto decide_now = [&]() -> const Decision& {
        Blackboard b(p);
        REQUIRE(b.set(p.input("heat").value(), std::int64_t{0}).ok());
        std::vector<Behaviour> candidates;
        for (const char* n : {"open_window", "close_window", "wait"}) candidates.push_back(p.behaviour(n).value());
        const Status s = d.decide(b, candidates, p.character("usual").value());
        REQUIRE_MESSAGE(s.ok(), s.error().message);
        return d.decision();
    };
    const std::string no_seed = "draws at random, but this decision has no seed";
    const Decision& unseeded = decide_now();   // no seed by default: the draw is the tie-break's fault
    CHECK(unseeded.executed() == 1);
    CHECK(unseeded.text().find(no_seed) != std::string::npos);

    REQUIRE(d.set_seed("5").ok());
    CHECK(decide_now().executed() == 2);   // wait
    CHECK(decide_now().executed() == 2);   // seeded afresh for each decision: the same choice again
    CHECK(decide_now().tie_break() == "stated");
    CHECK(decide_now().text().find(no_seed) == std::string::npos);
    REQUIRE(d.set_seed("1").ok());
    CHECK(decide_now().executed() == 1);   // close_window, chosen this time

    const Status bad = d.set_seed("1.5");
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().message.find("expected an integer seed") != std::string::npos);
    CHECK(decide_now().executed() == 1);   // the seed it had, 1, is kept
    REQUIRE(d.set_seed("5").ok());
    CHECK(decide_now().executed() == 2);

    REQUIRE(d.set_seed(std::nullopt).ok());   // no seed again
    CHECK(decide_now().text().find(no_seed) != std::string::npos);
}

TEST_CASE("api: Candidate::persons gives a per-person value's utilities in its list's order, and utility(i) none for it") {
    // tests/governor/perperson.policy: privacy is one utility per person seen; ann (shy) makes
    // filming intrude, and with nobody seen the robot films.
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "perperson.policy");
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    const Policy& p = *loaded.value;
    REQUIRE(p.values() == std::vector<std::string>{"resident", "privacy"});
    Decider d(p);
    auto decide_with = [&](const std::string& seen) -> const Decision& {
        auto request = parse_request(p, R"({"character": "usual", "candidates": ["film", "take_notes"], "blackboard": {"seen": )" + seen + "}}");
        REQUIRE_MESSAGE(request.ok(), request.error().message);
        const Status s = d.decide(request->blackboard, request->candidates, request->character);
        REQUIRE_MESSAGE(s.ok(), s.error().message);
        return d.decision();
    };
    const Decision& watched = decide_with(R"([{"name": "bob", "shy": false}, {"name": "ann", "shy": true}])");
    CHECK(watched.executed() == 1);   // take_notes: filming intrudes on ann
    const auto film = watched.candidate(0).persons(1);
    REQUIRE(film.size() == 2);
    CHECK(film[0].who == "bob");
    CHECK(film[0].utility == std::optional<double>(-0.2));
    CHECK(film[1].who == "ann");
    CHECK(film[1].utility == std::optional<double>(-0.8));
    CHECK(watched.candidate(1).persons(1)[1].utility == std::optional<double>(0.0));
    CHECK(watched.candidate(0).persons(0).empty());   // resident is a plain value
    CHECK(watched.candidate(0).utility(0) == std::optional<double>(0.6));
    CHECK_FALSE(watched.candidate(0).utility(1).has_value());   // a per-person value has no single utility
    CHECK(watched.candidate(0).utilities()[1] == 0.0);
    CHECK(watched.candidate(0).outcome() == "intrudes");
    CHECK_THROWS_AS((void)watched.candidate(0).persons(2), std::out_of_range);
    // The JSON decision, as `ethos decide --format json` and serve's answers give it.
    const nlohmann::ordered_json j = to_json(watched);
    CHECK(j["candidates"][0]["privacy"].dump() == R"([{"who":"bob","utility":-0.2},{"who":"ann","utility":-0.8}])");
    const Decision& empty = decide_with("[]");
    CHECK(empty.executed() == 0);   // film: nobody to intrude on
    CHECK(empty.candidate(0).persons(1).empty());
    CHECK(to_json(empty)["candidates"][0]["privacy"].dump() == "[]");
}

}  // namespace ethos::api_test
