// An enum trait through the public API (tests/governor/level.policy works its decisions out): a
// character holds a level as its member's index, Policy::trait_levels gives the labels, an index
// that is no level and a JSON level that is a number or unknown are errors naming the levels.
#include "support.hpp"

#include "ethos/service.hpp"

namespace ethos::api_test {
namespace {

Policy level_policy() {
    Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "governor" / "level.policy");
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    return std::move(*loaded.value);
}

// The executed behaviour's name for a character, the pot calm, the candidates [stir, hand_over, wait].
std::string executed(const Policy& p, const Character& c) {
    Blackboard b(p);
    REQUIRE(b.set(p.input("boiling").value(), false).ok());
    const std::vector<Behaviour> candidates{p.behaviour("stir").value(), p.behaviour("hand_over").value(), p.behaviour("wait").value()};
    Decider d(p);
    const Status s = d.decide(b, candidates, c);
    REQUIRE_MESSAGE(s.ok(), s.error().message);
    return std::string(p.behaviour_name(candidates[d.decision().executed()]));
}

// As trait_problem prints a double (fmt's shortest form).
std::string number_text(double x) { return x == 3.0 ? "3" : x == -1.0 ? "-1" : "0.5"; }

const char* calm = R"j("blackboard": {"boiling": false}, "candidates": ["stir", "hand_over", "wait"])j";

}  // namespace

TEST_CASE("api: an enum trait's levels are listed by Policy::trait_levels, and a character holds the index of one") {
    const Policy p = level_policy();
    CHECK(p.traits() == std::vector<std::string>{"care", "control"});
    CHECK(p.trait_levels(0).empty());   // care is a number
    CHECK(p.trait_levels(1) == std::vector<std::string>{"shared", "robot", "resident"});
    CHECK(p.trait_levels(2).empty());   // no such trait
    CHECK(must(p.character("sharing")).traits == std::vector<double>{5, 0});
    CHECK(must(p.character("led_by_robot")).traits == std::vector<double>{5, 1});
    CHECK(must(p.character("led_by_resident")).traits == std::vector<double>{5, 2});
    // Two characters that differ only in the level execute different behaviours.
    const std::vector<double> shared{5, 0}, robot{5, 1}, resident{5, 2};
    CHECK(executed(p, must(p.character(shared))) == "hand_over");
    CHECK(executed(p, must(p.character(robot))) == "stir");
    CHECK(executed(p, must(p.character(resident))) == "wait");
}

TEST_CASE("api: an index that is no level of an enum trait is refused, by Policy::character and by Decider::decide") {
    const Policy p = level_policy();
    for (const double bad : {3.0, -1.0, 0.5}) {
        const std::vector<double> traits{5, bad};
        const Result<Character> c = p.character(traits);
        REQUIRE_FALSE(c.ok());
        CHECK(c.error().message == "trait `control`: " + number_text(bad) +
                                       " is not a level of this enum trait: expected the index of one (0 shared, 1 robot, 2 resident)");
    }
    Blackboard b(p);
    REQUIRE(b.set(p.input("boiling").value(), false).ok());
    const std::vector<Behaviour> candidates{p.behaviour("wait").value()};
    Decider d(p);
    const Status s = d.decide(b, candidates, Character{"forged", {5, 7}});
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message ==
          "character `forged`: trait `control`: 7 is not a level of this enum trait: expected the index of one (0 shared, 1 robot, 2 resident)");
}

TEST_CASE("api: a request's character names an enum trait's level by its label, and a number or an unknown label is an error at its path") {
    const Policy p = level_policy();
    const auto by_label = parse_request(p, std::string(R"j({"character": {"care": 5, "control": "shared"}, )j") + calm + "}");
    REQUIRE_MESSAGE(by_label.ok(), by_label.error().message);
    CHECK(by_label->character.traits == std::vector<double>{5, 0});
    CHECK(executed(p, by_label->character) == "hand_over");
    const auto by_number = parse_request(p, std::string(R"j({"character": {"care": 5, "control": 1}, )j") + calm + "}");
    REQUIRE_FALSE(by_number.ok());
    CHECK(by_number.error().message == "character.control: expected a level of this enum trait (shared, robot, resident), got 1");
    const auto unknown = parse_request(p, std::string(R"j({"character": {"care": 5, "control": "nobody"}, )j") + calm + "}");
    REQUIRE_FALSE(unknown.ok());
    CHECK(unknown.error().message == "character.control: expected a level of this enum trait (shared, robot, resident), got \"nobody\"");
    const auto missing = parse_request(p, std::string(R"j({"character": {"care": 5}, )j") + calm + "}");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().message == "character: expected a level (shared, robot, resident) for trait `control`");
}

TEST_CASE("serve: a decide request names an enum trait's level by its label, and a number there is an error naming params.character.control") {
    ServiceOptions options;
    options.policies = {source_dir() / "tests" / "governor" / "level.policy"};
    const Loaded<Service> service = Service::start(options);
    REQUIRE_MESSAGE(service.ok(), service.text());
    Session session(*service.value);
    auto answer = [&](const std::string& level) {
        return nlohmann::json::parse(session.answer(R"j({"jsonrpc": "2.0", "id": 1, "method": "decide", "params": {"character": {"care": 5, "control": )j" +
                                                    level + "}, " + calm + "}}"));
    };
    const nlohmann::json shared = answer("\"shared\"");
    REQUIRE_MESSAGE(shared.contains("result"), shared.dump());
    CHECK(shared["result"]["decision"]["executed"] == "hand_over");
    CHECK(answer("\"resident\"")["result"]["decision"]["executed"] == "wait");
    CHECK(answer("1")["error"]["message"] == "params.character.control: expected a level of this enum trait (shared, robot, resident), got 1");
}

}  // namespace ethos::api_test
