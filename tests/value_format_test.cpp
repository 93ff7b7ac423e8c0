// The value formatter (engine/graph/format.hpp): the exact texts of ints, numbers (Python's repr,
// nan and infinities included), strings, enums, behaviours, lists and records, as the language
// shows them in a string and as a reader sees them.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "engine/graph/format.hpp"
#include "engine/graph/graph.hpp"

namespace ethos::test {
namespace {

using graph::Value;

graph::Program program() {
    graph::Program p;
    p.behaviours = {"remind", "snooze"};
    p.enums.push_back({"Command", {"snooze", "acknowledge"}, {"SNOOZE", "ACKNOWLEDGE"}, {1, 2}, {}});
    return p;
}

// Appended, not `"<" + temporary`: g++ 12 at -O3 reports a false -Wrestrict there.
std::string bracketed(std::string_view s) {
    std::string out = "<";
    out += s;
    out += '>';
    return out;
}

}  // namespace

TEST_CASE("value format: python_repr of doubles") {
    using graph::python_repr;
    CHECK(python_repr(1.0) == "1.0");
    CHECK(python_repr(-2.5) == "-2.5");
    CHECK(python_repr(0.1) == "0.1");
    CHECK(python_repr(0.0) == "0.0");
    CHECK(python_repr(-0.0) == "-0.0");
    CHECK(python_repr(1.0 / 3.0) == "0.3333333333333333");
    CHECK(python_repr(0.0001) == "0.0001");
    CHECK(python_repr(0.00001) == "1e-05");
    CHECK(python_repr(1234.5e-10) == "1.2345e-07");
    CHECK(python_repr(1e15) == "1000000000000000.0");
    CHECK(python_repr(1e16) == "1e+16");
    CHECK(python_repr(-1.5e300) == "-1.5e+300");
    CHECK(python_repr(std::numeric_limits<double>::quiet_NaN()) == "nan");
    CHECK(python_repr(std::numeric_limits<double>::infinity()) == "inf");
    CHECK(python_repr(-std::numeric_limits<double>::infinity()) == "-inf");
}

TEST_CASE("value format: the language's text of scalars") {
    const graph::Program p = program();
    CHECK(graph::language_text(Value::none(), p) == "none");
    CHECK(graph::language_text(Value::of_bool(true), p) == "true");
    CHECK(graph::language_text(Value::of_bool(false), p) == "false");
    CHECK(graph::language_text(Value::of_int(42), p) == "42");
    CHECK(graph::language_text(Value::of_int(std::numeric_limits<std::int64_t>::min()), p) == "-9223372036854775808");
    CHECK(graph::language_text(Value::of_number(3.0), p) == "3.0");
    CHECK(graph::language_text(Value::of_number(std::nan("")), p) == "nan");
    CHECK(graph::language_text(Value::of_string("it's"), p) == "it's");
    CHECK(graph::language_text(Value::of_enum(0, 1), p) == "ACKNOWLEDGE");
    CHECK(graph::language_text(Value::of_behaviour(1), p) == "snooze");
    Value bin;
    bin.kind = graph::Kind::bin;
    bin.ref = 3;
    CHECK(graph::language_text(bin, p) == "bin 3");
    CHECK(graph::language_text(Value::of_dist({}), p) == "distribution");
}

TEST_CASE("value format: lists quote their strings, records do not") {
    const graph::Program p = program();
    const Value record = Value::of_list({Value::of_string("a"), Value::of_int(1), Value::of_list({Value::of_string("b")})},
                                        graph::Kind::record);
    const Value list = Value::of_list({Value::of_string("safety"), Value::of_number(2.0), record, Value::of_enum(0, 0)});
    CHECK(graph::language_text(list, p) == "['safety', 2.0, (a, 1, ['b']), SNOOZE]");
    CHECK(graph::python_list(list, p) == "['safety', 2.0, (a, 1, ['b']), SNOOZE]");
    CHECK(graph::language_text(record, p) == "(a, 1, ['b'])");
    CHECK(graph::python_list(Value::of_list({}), p) == "[]");
}

TEST_CASE("value format: a reader sees every string quoted and cleaned, and unknown names by number") {
    const graph::Program p = program();
    const Value record = Value::of_list({Value::of_string("a"), Value::of_behaviour(0)}, graph::Kind::record);
    CHECK(graph::display_text(Value::of_string("x"), p, bracketed) == "'<x>'");
    CHECK(graph::display_text(record, p, bracketed) == "('<a>', <remind>)");
    CHECK(graph::display_text(Value::of_list({record, Value::of_enum(0, 1)}), p, bracketed) == "[('<a>', <remind>), <ACKNOWLEDGE>]");
    CHECK(graph::display_text(Value::of_enum(4, 2), p, bracketed) == "enum 4.2");
    CHECK(graph::display_text(Value::of_behaviour(9), p, bracketed) == "#9");
    CHECK(graph::display_text(Value::of_int(-7), p, nullptr) == "-7");
}

}  // namespace ethos::test
