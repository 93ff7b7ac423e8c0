// List inputs of every element kind set through the C++ Blackboard (no JSON): each list changes
// what the governor executes, and a wrong element is refused by its index.
#include <array>

#include "support.hpp"

namespace ethos::api_test {
namespace {

// Three rules, each reading one list: a baby at home or anyone napping forbids vacuuming, and a
// room tidied already forbids tidying again; `wait` is the last resort.
const char* const home_text = R"(input at_home: list<string> "who is at home besides the robot";
input napping: list<bool> "per room, whether someone naps there";
input done: list<behaviour> "what the robot did today";

behaviour vacuum "VAC" "vacuum the floors";
behaviour tidy "TIDY" "tidy up";
behaviour wait "WAIT" "wait";

traits {
  care: number in [0, 10] "how much the robot weighs the household's comfort";
}

character usual { care: 5; }

value comfort { trait: care; utility: 0.1; }

rule 1 "Do not vacuum with a baby at home" {
  when contains(at_home, "baby");
  forbid vacuum;
}
rule 2 "Do not vacuum while someone naps" {
  when any(n in napping: n);
  forbid vacuum;
}
rule 3 "Do not tidy twice a day" {
  when contains(done, tidy);
  forbid tidy;
}

fn t_pos(c: number) -> number = (10 - c) / 10;
fn t_neg(c: number) -> number = (c - 10) / 10;

record stake { name: string, utility: number, negative: threshold }
record situation { rules: list<int>, values: list<stake> }
enum rulings { forbidden, allowed }
record ruling { outcome: rulings, desirability: int }

fn considerate(s: situation) -> ruling =
  if len(s.rules) > 0 then ruling(outcome: rulings.forbidden, desirability: 0)
  else ruling(outcome: rulings.allowed, desirability: 1);

explanations plain for considerate {
  forbidden: "{action} breaks a rule.";
  allowed: "{action} is allowed.";
}

governor home {
  values: [comfort];
  positive_threshold: t_pos;
  negative_threshold: t_neg;
  explanations: plain;
  evaluator: considerate;
}
)";

const Policy& home_policy() {
    static const Policy p = [] {
        Loaded<Policy> loaded = Policy::load({Source{"home.policy", home_text}});
        REQUIRE_MESSAGE(loaded, loaded.text());
        return *loaded.value;
    }();
    return p;
}

// What the governor executes with these lists, of vacuum, tidy and wait in that order.
std::string executed(const std::vector<std::string>& at_home, std::span<const bool> napping, std::span<const Behaviour> done) {
    const Policy& p = home_policy();
    Blackboard b(p);
    must_ok(b.set(must(p.input("at_home")), std::span<const std::string>(at_home)));
    must_ok(b.set(must(p.input("napping")), napping));
    must_ok(b.set(must(p.input("done")), done));
    const std::array<Behaviour, 3> candidates{must(p.behaviour("vacuum")), must(p.behaviour("tidy")), must(p.behaviour("wait"))};
    Decider d(p);
    must_ok(d.decide(b, candidates, must(p.character("usual"))));
    return std::string(p.behaviour_name(candidates[d.decision().executed()]));
}

}  // namespace

TEST_CASE("api: list<string>, list<bool> and list<behaviour> inputs set through the Blackboard decide") {
    const Policy& p = home_policy();
    const std::array<bool, 2> awake{false, false}, nap{false, true};
    const std::array<Behaviour, 1> tidied{must(p.behaviour("tidy"))};
    CHECK(executed({}, awake, {}) == "vacuum");
    CHECK(executed({"ann", "baby"}, awake, {}) == "tidy");       // rule 1, from the strings
    CHECK(executed({"ann"}, nap, {}) == "tidy");                 // rule 2, from the bools
    CHECK(executed({"baby"}, awake, tidied) == "wait");          // rules 1 and 3, from the behaviours
    // The string_view overload gives the same list.
    Blackboard b(p);
    const std::array<std::string_view, 1> views{"baby"};
    must_ok(b.set(must(p.input("at_home")), std::span<const std::string_view>(views)));
}

TEST_CASE("api: a list's element of the wrong kind is refused by its index") {
    const Policy& p = home_policy();
    Blackboard b(p);
    const std::array<bool, 1> flags{true};
    const std::array<std::string_view, 2> names{"ann", "bob"};
    const std::array<Behaviour, 2> acts{must(p.behaviour("tidy")), Behaviour{7}};
    CHECK(error_of(b.set(must(p.input("at_home")), flags)) == "blackboard.at_home: [0]: expected a string, got true");
    CHECK(error_of(b.set(must(p.input("napping")), std::span<const std::string_view>(names))) ==
          "blackboard.napping: [0]: expected a bool, got the string \"ann\"");
    CHECK(error_of(b.set(must(p.input("done")), acts)) == "blackboard.done: [1]: expected a behaviour of this policy");
    CHECK(error_of(b.set(must(p.input("done")), flags)) == "blackboard.done: [0]: expected a behaviour, got true");
    CHECK(error_of(b.set(must(p.input("napping")), acts)) == "blackboard.napping: [0]: expected a bool, got a behaviour");
    CHECK(error_of(b.complete()) == "blackboard.at_home: its last value was refused (expected list<string>)");
}

}  // namespace ethos::api_test
