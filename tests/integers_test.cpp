// Integer arithmetic at its edges (issue 15, class 1): every operation on ints is checked, so
// that the smallest int, overflows and absurd digit counts are a candidate's fault, positioned,
// with the rules deciding — never a trap (SIGFPE), never a wrong number.
#include <doctest/doctest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "engine/graph/value.hpp"
#include "golden.hpp"
#include "support/loaded_governor.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;

constexpr std::int64_t min_int = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t max_int = std::numeric_limits<std::int64_t>::max();

// tests/governor/integers.policy computes `probe` by operation `op` on the inputs n, m and x.
struct Integers {
    std::unique_ptr<LoadedGovernor> loaded = load_governor(source_dir() / "tests" / "governor" / "integers.policy");

    governor::Decision decide(int op, std::int64_t n, std::int64_t m, double x = 0) {
        return loaded->decide({{"character", "middling"},
                               {"candidates", {"act", "wait"}},
                               {"blackboard", {{"op", op}, {"n", n}, {"m", m}, {"x", x}}}});
    }

    // The fault of both candidates (the utility is per candidate), without the fixture's folder.
    std::string fault(const governor::Decision& d) {
        REQUIRE(d.candidates.size() == 2);
        REQUIRE(d.candidates[0].fault);
        REQUIRE(d.candidates[1].fault);
        CHECK(d.candidates[0].fault->text() == d.candidates[1].fault->text());
        CHECK(d.executed == 1);   // the rules alone: act breaks rule 1
        std::string text = d.candidates[0].fault->text();
        const std::string dir = (source_dir() / "tests" / "governor").string() + "/";
        if (const auto at = text.find(dir); at != std::string::npos) text.erase(at, dir.size());
        return text;
    }

    // The autonomy utility: 0.5 when the probe is positive, -0.5 when not.
    double autonomy(const governor::Decision& d) {
        REQUIRE_FALSE(d.candidates[0].fault);
        return d.candidates[0].utilities[0];
    }
};

}  // namespace

TEST_CASE("integers: the fixture decides without a fault on ordinary values") {
    Integers f;
    REQUIRE(f.loaded->problems == "");
    CHECK(f.autonomy(f.decide(0, 7, 3)) == 0.5);    // 7 % 3 = 1
    CHECK(f.autonomy(f.decide(0, -7, 3)) == 0.5);   // Python's %: 2
    CHECK(f.autonomy(f.decide(0, 7, -3)) == -0.5);  // -2
    CHECK(f.autonomy(f.decide(3, max_int - 1, 1)) == 0.5);
    CHECK(f.autonomy(f.decide(4, min_int + 1, 1)) == -0.5);
    CHECK(f.autonomy(f.decide(1, min_int + 1, 0)) == 0.5);
}

TEST_CASE("integers: the smallest int by -1 leaves 0, and does not trap") {
    Integers f;
    CHECK(f.autonomy(f.decide(0, min_int, -1)) == -0.5);
    CHECK(f.autonomy(f.decide(0, max_int, -1)) == -0.5);
    CHECK(f.fault(f.decide(0, 5, 0)) == "the utility of `autonomy`: integer remainder by zero (at integers.policy:30:34)");
}

TEST_CASE("integers: every overflow is a positioned fault, with the operation that overflowed") {
    Integers f;
    CHECK(f.fault(f.decide(1, min_int, 0)) ==
          "the utility of `autonomy`: integer overflow: abs(-9223372036854775808) does not fit in an int (at integers.policy:31:26)");
    CHECK(f.fault(f.decide(2, min_int, 0)) ==
          "the utility of `autonomy`: integer overflow: -(-9223372036854775808) does not fit in an int (at integers.policy:32:26)");
    CHECK(f.fault(f.decide(3, max_int, 1)) ==
          "the utility of `autonomy`: integer overflow: 9223372036854775807 + 1 does not fit in an int (at integers.policy:33:26)");
    CHECK(f.fault(f.decide(4, min_int, 1)) ==
          "the utility of `autonomy`: integer overflow: -9223372036854775808 - 1 does not fit in an int (at integers.policy:34:26)");
    CHECK(f.fault(f.decide(5, max_int, 2)) ==
          "the utility of `autonomy`: integer overflow: 9223372036854775807 * 2 does not fit in an int (at integers.policy:35:26)");
    CHECK(f.fault(f.decide(6, max_int, 1)) == "the utility of `autonomy`: integer overflow in the sum (at integers.policy:36:26)");
    CHECK(f.fault(f.decide(7, 0, 0, 1e19)) == "the utility of `autonomy`: the value does not fit in an int (at integers.policy:37:26)");
    // The largest double below 2^63 fits; 2^63 does not.
    CHECK(f.autonomy(f.decide(7, 0, 0, 9223372036854774784.0)) == 0.5);
    CHECK(f.fault(f.decide(7, 0, 0, 9223372036854775808.0)) ==
          "the utility of `autonomy`: the value does not fit in an int (at integers.policy:37:26)");
    CHECK(f.autonomy(f.decide(8, 0, 0, -9223372036854775808.0)) == -0.5);   // ceil(-2^63) is the smallest int
    CHECK(f.fault(f.decide(8, 0, 0, -1e300)) == "the utility of `autonomy`: the value does not fit in an int (at integers.policy:38:10)");
}

TEST_CASE("integers: round with an absurd number of digits rounds as at ±400 places, not at a wrapped count") {
    Integers f;
    // The wellbeing utility is round(0.25, n, half_even).
    auto wellbeing = [&](std::int64_t digits) {
        const governor::Decision d = f.decide(0, digits, 1);
        REQUIRE_FALSE(d.candidates[0].fault);
        return d.candidates[0].utilities[1];
    };
    CHECK(wellbeing(9'000'000'000'000'000'000) == 0.25);
    CHECK(wellbeing(4'294'967'296) == 0.25);   // 2^32: 0 when truncated to an int
    CHECK(wellbeing(1) == 0.2);                // half to even
    CHECK(wellbeing(0) == 0.0);
    CHECK(wellbeing(min_int) == 0.0);
}

// Ints and numbers are ordered exactly, as Python orders them: past 2^53 a double rounds, and an
// order taken in doubles would call 2^53 + 1 equal to 2.0^53 (so `max` kept the wrong int).
TEST_CASE("integers: ints and numbers compare exactly, across the range where doubles round") {
    using graph::Value;
    const Value big = Value::of_int(9007199254740993), two_53 = Value::of_number(9007199254740992.0);
    CHECK(graph::compare_numbers(big, two_53) > 0);
    CHECK(graph::compare_numbers(two_53, big) < 0);
    CHECK_FALSE(graph::equal(big, two_53));
    CHECK(graph::equal(Value::of_int(9007199254740992), two_53));
    CHECK(graph::compare_numbers(Value::of_int(max_int), Value::of_number(9223372036854775808.0)) < 0);
    CHECK(graph::compare_numbers(Value::of_int(min_int), Value::of_number(-9223372036854775808.0)) == 0);
    CHECK(graph::compare_numbers(Value::of_int(-1), Value::of_number(-0.5)) < 0);
    CHECK(graph::compare_numbers(Value::of_int(0), Value::of_number(-0.0)) == 0);
    CHECK(graph::compare_numbers(Value::of_int(3), Value::of_number(std::numeric_limits<double>::quiet_NaN())) ==
          std::partial_ordering::unordered);
    // Through a policy: max, min, a reduction, the comparisons and floor, in the decision's trace.
    const Run run = run_ethos(source_dir() / "tests" / "decide",
                              "decide ../governor/int_min_max_exact.policy --input int_min_max_exact.json --format json");
    REQUIRE(run.exit_code == 0);
    const json c = json::parse(run.output)["candidates"][0];
    CHECK(c["top"] == 9007199254740993);
    CHECK(c["low"] == 9007199254740992);
    CHECK(c["top_of_list"] == 9007199254740993);
    CHECK(c["above"] == true);
    CHECK(c["same"] == false);
    CHECK(c["floored"] == 9007199254740993);   // floor of an int is the int
}

}  // namespace ethos::test
