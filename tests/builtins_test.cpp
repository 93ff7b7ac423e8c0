// The table of built-in functions (engine/builtins/registry.hpp): every entry complete and its
// name unique, the section of docs/language.md written from it, and the built-ins' results and
// faults, evaluated alone and through a policy.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "engine/analysis/trait_use.hpp"
#include "engine/builtins/call.hpp"
#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/python_random.hpp"
#include "golden.hpp"
#include "support/loaded_governor.hpp"

namespace ethos::test {
namespace {

using graph::Kind;
using graph::Value;

// A built-in evaluated on its own: its faults are kept rather than positioned.
struct LoneCall final : builtins::Call {
    explicit LoneCall(const std::vector<Value>& args, std::string_view text = {}) : Call(args, text) {}
    std::string fault;
    governor::Program empty;
    builtins::BinsCache cache;

    Value fail(std::string message) override {
        if (fault.empty()) fault = std::move(message);
        return Value::none();
    }
    Value number(double x) override { return std::isfinite(x) ? Value::of_number(x) : fail("not finite"); }
    bool string_fits(std::size_t bytes) override { return bytes <= builtins::max_string_bytes; }
    std::string to_text(const Value& v) const override {
        return v.kind == Kind::integer ? std::to_string(v.integer) : graph::python_repr(v.number);
    }
    std::string pylist(const Value&) const override { return "[]"; }
    const governor::Program& program() const override { return empty; }
    builtins::BinsCache& bins_cache() override { return cache; }
    std::uint64_t budget = 1000;   // the operations a made list may cost
    graph::ListPool pool;
    graph::ListPool::Items new_list(std::size_t elements) override {
        if (elements > budget) {
            fail(fmt::format("a list of {} elements is over the budget", elements));
            return nullptr;
        }
        budget -= elements;
        return pool.take();
    }
    num::PythonRandom* generator = nullptr;   // none: a draw faults
    num::PythonRandom* random() override { return generator; }
};

// Evaluates built-in `name` on `args`; `fault` gets what it faulted with.
Value evaluate(std::string_view name, const std::vector<Value>& args, std::string* fault = nullptr) {
    const auto index = builtins::find(name);
    REQUIRE(index);
    LoneCall call(args);
    Value v = builtins::at(*index).evaluate(call);
    if (fault) *fault = call.fault;
    else CHECK_MESSAGE(call.fault.empty(), call.fault);
    return v;
}

}  // namespace

TEST_CASE("builtins: every entry has a unique name, its parameters, an evaluation, a signature and a line of docs") {
    std::set<std::string_view> names;
    std::size_t uncallable = 0;
    for (const builtins::Builtin& b : builtins::all()) {
        INFO("built-in: ", std::string(b.name));
        CHECK(!b.name.empty());
        CHECK(names.insert(b.name).second);
        CHECK(static_cast<bool>(b.evaluate));
        CHECK(!b.doc.empty());
        CHECK(b.doc.back() != '.');   // the docs add it
        CHECK(!b.signature.empty());
        if (!b.callable) {
            ++uncallable;
            CHECK(b.typing == builtins::Typing::interpolation);
            CHECK_FALSE(builtins::find(b.name));
            continue;
        }
        REQUIRE(builtins::find(b.name));
        CHECK(&builtins::at(*builtins::find(b.name)) == &b);
        CHECK((b.param_count() >= 1 || b.draws));   // random() alone takes nothing
        for (std::size_t i = b.param_count(); i < builtins::max_params; ++i) CHECK(b.params[i].name.empty());
        // Each overload of the signature names the function and its parameters, in order.
        std::string_view rest = b.signature;
        while (!rest.empty()) {
            const std::size_t cut = rest.find(" | ");
            const std::string_view overload = rest.substr(0, cut);
            CHECK(overload.starts_with(std::string(b.name) + "("));
            std::size_t at = 0;
            for (std::size_t i = 0; i < b.param_count(); ++i) {
                at = overload.find(b.params[i].name, at);
                CHECK_MESSAGE(at != std::string_view::npos, "the signature leaves out ", std::string(b.params[i].name));
            }
            rest = cut == std::string_view::npos ? std::string_view{} : rest.substr(cut + 3);
        }
        const bool numbers = b.typing == builtins::Typing::numbers_to_number || b.typing == builtins::Typing::numbers_to_int ||
                             b.typing == builtins::Typing::numbers_to_bool || b.typing == builtins::Typing::numbers_keep_kind;
        for (std::size_t i = 0; i < b.param_count(); ++i) {
            // A generic rule names each argument in its diagnostics; a left-out argument needs a name.
            if (numbers) CHECK(!b.params[i].what.empty());
            if (b.params[i].fallback) CHECK(b.arity == builtins::Arity::named);
        }
        if (b.arity == builtins::Arity::named) {
            CHECK(b.required <= b.param_count());
            for (std::size_t i = b.required; i < b.param_count(); ++i) CHECK(b.params[i].fallback);
        } else {
            CHECK(b.required == 0);
        }
        if (b.arity == builtins::Arity::two_or_more) CHECK(b.param_count() == 1);
    }
    CHECK(uncallable == 1);
    CHECK_FALSE(builtins::at(builtins::interpolation()).callable);
    CHECK_FALSE(builtins::find("receive"));   // the scenario interpreter's, not a built-in of the table
}

// The section is rewritten, not compared, when ETHOS_UPDATE_BUILTINS_DOCS is set:
// tools/update-builtins-docs runs this test so.
TEST_CASE("docs: the built-ins section of docs/language.md is the one written from the table") {
    const std::filesystem::path path = source_dir() / "docs" / "language.md";
    std::string page = read_file(path);
    const std::size_t begin = page.find(builtins::reference_begin);
    const std::size_t end = page.find(builtins::reference_end, begin == std::string::npos ? 0 : begin);
    REQUIRE_MESSAGE(begin != std::string::npos, "docs/language.md has no line ", std::string(builtins::reference_begin));
    REQUIRE_MESSAGE(end != std::string::npos, "docs/language.md has no line ", std::string(builtins::reference_end));
    const std::size_t length = end + builtins::reference_end.size() - begin;
    const std::string expected = builtins::reference_section();
    if (std::getenv("ETHOS_UPDATE_BUILTINS_DOCS")) {
        page.replace(begin, length, expected);
        std::ofstream(path, std::ios::binary) << page;
        MESSAGE("rewrote the built-ins section of ", path.string());
        return;
    }
    const std::string actual = page.substr(begin, length);
    CHECK_MESSAGE(actual == expected, "docs/language.md's built-ins differ from the table; run tools/update-builtins-docs:\n",
                  line_diff(expected, actual));
}

TEST_CASE("builtins: min and max keep the first of equals and are exact across ints and numbers") {
    const Value big = Value::of_int(9007199254740993), two_53 = Value::of_number(9007199254740992.0);
    CHECK(evaluate("max", {two_53, big}).kind == Kind::number);
    CHECK(evaluate("max", {two_53, big}).number == 9007199254740992.0);
    CHECK(evaluate("max", {Value::of_int(9007199254740992), big}).integer == 9007199254740993);
    CHECK(evaluate("min", {Value::of_int(3), Value::of_int(-4), Value::of_int(7)}).integer == -4);
    std::string fault;
    evaluate("abs", {Value::of_int(std::numeric_limits<std::int64_t>::min())}, &fault);
    CHECK(fault == "integer overflow: abs(-9223372036854775808) does not fit in an int");
}

TEST_CASE("builtins: clamp holds a value within its bounds, exactly, and gives an int when every argument is one") {
    const auto i = [](std::int64_t v) { return Value::of_int(v); };
    const auto x = [](double v) { return Value::of_number(v); };
    CHECK(evaluate("clamp", {i(7), i(0), i(5)}).kind == Kind::integer);
    CHECK(evaluate("clamp", {i(7), i(0), i(5)}).integer == 5);
    CHECK(evaluate("clamp", {i(-3), i(0), i(5)}).integer == 0);
    CHECK(evaluate("clamp", {i(3), i(0), i(5)}).integer == 3);
    CHECK(evaluate("clamp", {i(9), i(4), i(4)}).integer == 4);   // equal bounds hold everything at them
    CHECK(evaluate("clamp", {x(2.5), x(-1.0), x(1.0)}).number == 1.0);
    CHECK(evaluate("clamp", {x(-0.25), x(-1.0), x(1.0)}).number == -0.25);
    // A number among the arguments makes the result a number, whichever argument is chosen.
    const Value mixed = evaluate("clamp", {i(1), x(0.5), i(2)});
    CHECK(mixed.kind == Kind::number);
    CHECK(mixed.number == 1.0);
    // Past 2^53 ints are compared as ints, and an int with a number exactly, as `<` compares.
    CHECK(evaluate("clamp", {i(9007199254740992), i(9007199254740993), i(9007199254740995)}).integer == 9007199254740993);
    CHECK(evaluate("clamp", {i(9007199254740996), i(9007199254740993), i(9007199254740995)}).integer == 9007199254740995);
    const Value above = evaluate("clamp", {i(9007199254740993), i(0), x(9007199254740992.0)});
    CHECK(above.kind == Kind::number);
    CHECK(above.number == 9007199254740992.0);
}

TEST_CASE("builtins: clamp faults when its bounds are the wrong way round or an argument is nan") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::string fault;
    evaluate("clamp", {Value::of_int(1), Value::of_int(3), Value::of_int(1)}, &fault);
    CHECK(fault == "`clamp` needs lo <= hi, but lo is 3 and hi is 1");
    evaluate("clamp", {Value::of_number(1.0), Value::of_number(0.5), Value::of_number(0.25)}, &fault);
    CHECK(fault == "`clamp` needs lo <= hi, but lo is 0.5 and hi is 0.25");
    for (const std::vector<Value>& args : {std::vector<Value>{Value::of_number(nan), Value::of_int(0), Value::of_int(1)},
                                           std::vector<Value>{Value::of_int(0), Value::of_number(nan), Value::of_int(1)},
                                           std::vector<Value>{Value::of_int(0), Value::of_int(0), Value::of_number(nan)}}) {
        evaluate("clamp", args, &fault);
        CHECK(fault == "`clamp` of a value that is not a number (nan)");
    }
}

TEST_CASE("builtins: the trait analysis takes clamp as rising in each of its arguments") {
    graph::Graph g;
    const auto add = [&](graph::Op op, graph::NodeId a = graph::no_node, std::vector<graph::NodeId> args = {}, Value v = {}) {
        graph::Node n;
        n.op = op;
        n.a = op == graph::Op::trait ? 0 : a;
        if (op == graph::Op::native) n.b = *builtins::find("clamp");
        n.args = std::move(args);
        n.constant = std::move(v);
        return g.add(std::move(n));
    };
    const graph::NodeId trait = add(graph::Op::trait), zero = add(graph::Op::constant, graph::no_node, {}, Value::of_number(0)),
                        one = add(graph::Op::constant, graph::no_node, {}, Value::of_number(1));
    const analysis::TraitUse rising = analysis::trait_use(g, add(graph::Op::native, graph::no_node, {trait, zero, one}));
    CHECK(rising.traits == 1);
    CHECK(rising.monotone);
    CHECK(analysis::trait_use(g, add(graph::Op::native, graph::no_node, {zero, trait, one})).monotone);
    // Rising in one argument and falling in another: no direction.
    const graph::NodeId falling = add(graph::Op::neg, trait);
    CHECK_FALSE(analysis::trait_use(g, add(graph::Op::native, graph::no_node, {falling, trait, one})).monotone);
}

TEST_CASE("builtins: clamp through a policy, its results traced and its fault the candidate's, at the call") {
    using nlohmann::json;
    const Run run = run_ethos(source_dir() / "tests" / "decide", "decide ../governor/clamp.policy --input clamp.json --format json");
    REQUIRE(run.exit_code == 0);
    const json c = json::parse(run.output)["candidates"][0];
    CHECK(c["held"] == 5);
    CHECK(c["held_number"] == 1.0);
    CHECK(c["mixed"] == 2.0);
    CHECK(c["exact"] == 9007199254740993);

    const auto loaded = load_governor(source_dir() / "tests" / "governor" / "clamp.policy");
    REQUIRE(loaded->problems == "");
    const auto decide = [&](std::int64_t lo, std::int64_t hi) {
        return loaded->decide({{"character", "middling"},
                               {"candidates", {"act", "wait"}},
                               {"blackboard", {{"n", 2}, {"lo", lo}, {"hi", hi}, {"x", 0.5}}}});
    };
    const governor::Decision fine = decide(-5, 5);
    REQUIRE_FALSE(fine.candidates[0].fault);
    CHECK(fine.candidates[0].utilities[0] == 0.5);   // clamp(2, -5, 5) = 2 > 0
    CHECK(decide(-5, -1).candidates[0].utilities[0] == -0.5);   // clamp(2, -5, -1) = -1
    const governor::Decision wrong = decide(3, 1);
    REQUIRE(wrong.candidates.size() == 2);
    REQUIRE(wrong.candidates[1].fault);
    std::string text = wrong.candidates[1].fault->text();
    const std::string dir = (source_dir() / "tests" / "governor").string() + "/";
    if (const auto at = text.find(dir); at != std::string::npos) text.erase(at, dir.size());
    CHECK(text == "the utility of `autonomy`: `clamp` needs lo <= hi, but lo is 3 and hi is 1 (at clamp.policy:8:17)");
    CHECK(wrong.executed == 1);   // the rules alone: act breaks rule 1, so wait
}

// The draws follow CPython: with python3, r = random.Random(2026); r.random(), r.randrange(10**12),
// r.randrange(-10, 10, 3), r.choice(['a', 'b', 'c']), then r.shuffle([1, 2, 3, 4, 5]).
TEST_CASE("builtins: random, randrange, choice and shuffle draw from the run's generator as python3 does, and fault without one") {
    num::PythonRandom rng = num::PythonRandom::from_int(2026);
    const auto draw = [&](std::string_view name, std::vector<Value> args, std::string* fault = nullptr) {
        const auto index = builtins::find(name);
        REQUIRE(index);
        CHECK(builtins::at(*index).draws);
        LoneCall call(args);
        call.generator = &rng;
        Value v = builtins::at(*index).evaluate(call);
        if (fault) *fault = call.fault;
        else CHECK_MESSAGE(call.fault.empty(), call.fault);
        return v;
    };
    CHECK(draw("random", {}).number == 0x1.e7ea40a393788p-4);
    CHECK(draw("randrange", {Value::of_int(1'000'000'000'000)}).integer == 710867865659);
    CHECK(draw("randrange", {Value::of_int(-10), Value::of_int(10), Value::of_int(3)}).integer == 8);
    CHECK(draw("choice", {Value::of_list({Value::of_string("a"), Value::of_string("b"), Value::of_string("c")})}).text == "a");
    const Value shuffled = draw("shuffle", {Value::of_list({Value::of_int(1), Value::of_int(2), Value::of_int(3), Value::of_int(4), Value::of_int(5)})});
    std::vector<std::int64_t> order;
    for (const Value& x : *shuffled.items) order.push_back(x.integer);
    CHECK(order == std::vector<std::int64_t>{1, 5, 3, 4, 2});

    std::string fault;
    draw("randrange", {Value::of_int(5), Value::of_int(5)}, &fault);
    CHECK(fault == "`randrange(5, 5)` is an empty range: it holds no int to draw");
    draw("randrange", {Value::of_int(0), Value::of_int(9), Value::of_int(0)}, &fault);
    CHECK(fault == "`randrange(0, 9, 0)` has a step of 0");
    draw("choice", {Value::of_list({})}, &fault);
    CHECK(fault == "`choice` of an empty list: there is nothing to choose from");
    evaluate("random", {}, &fault);   // no generator: a run without a seed
    CHECK(fault == "`random` draws from the run's random generator, but this run has no seed: give the scenario `seed <int>;` or run with `--seed <int>`");
}

}  // namespace ethos::test

namespace ethos::test {
namespace {

std::vector<std::string> texts(const Value& list) {
    std::vector<std::string> out;
    for (const Value& x : *list.items) out.push_back(x.text);
    return out;
}

}  // namespace

TEST_CASE("builtins: split is Python's str.split by a separator, empty pieces kept") {
    const auto s = [](std::string v) { return Value::of_string(std::move(v)); };
    CHECK(texts(evaluate("split", {s("hall/kitchen/bedroom"), s("/")})) == std::vector<std::string>{"hall", "kitchen", "bedroom"});
    CHECK(texts(evaluate("split", {s("/a//b/"), s("/")})) == std::vector<std::string>{"", "a", "", "b", ""});
    CHECK(texts(evaluate("split", {s(""), s(",")})) == std::vector<std::string>{""});
    CHECK(texts(evaluate("split", {s("a::b:c"), s("::")})) == std::vector<std::string>{"a", "b:c"});
    CHECK(texts(evaluate("split", {s("aaa"), s("aa")})) == std::vector<std::string>{"", "a"});
    std::string fault;
    evaluate("split", {s("a,b"), s("")}, &fault);
    CHECK(fault == "`split` by an empty separator");
}

TEST_CASE("builtins: starts_with and ends_with compare bytes") {
    const auto s = [](std::string v) { return Value::of_string(std::move(v)); };
    CHECK(evaluate("starts_with", {s("room_12"), s("room_")}).boolean);
    CHECK_FALSE(evaluate("starts_with", {s("room"), s("room_")}).boolean);
    CHECK(evaluate("starts_with", {s("x"), s("")}).boolean);
    CHECK(evaluate("ends_with", {s("room_12"), s("_12")}).boolean);
    CHECK_FALSE(evaluate("ends_with", {s("room_12"), s("_1")}).boolean);
    CHECK_FALSE(evaluate("ends_with", {s("Room"), s("room")}).boolean);
}

TEST_CASE("builtins: range counts from 0 and append adds at the end, both paid for per element") {
    const Value r = evaluate("range", {Value::of_int(4)});
    REQUIRE(r.items);
    REQUIRE(r.items->size() == 4);
    CHECK((*r.items)[0].integer == 0);
    CHECK((*r.items)[3].integer == 3);
    CHECK(evaluate("range", {Value::of_int(0)}).items->empty());
    const Value a = evaluate("append", {r, Value::of_int(9)});
    REQUIRE(a.items->size() == 5);
    CHECK((*a.items)[4].integer == 9);
    CHECK(r.items->size() == 4);   // a value: the list appended to is unchanged
    std::string fault;
    evaluate("range", {Value::of_int(-1)}, &fault);
    CHECK(fault == "`range` of a negative count (-1)");
    evaluate("range", {Value::of_int(1001)}, &fault);
    CHECK(fault == "a list of 1001 elements is over the budget");
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("builtins: parse reads a label back into its enum's member, byte for byte, and none for any other text") {
    const auto index = builtins::find("parse");
    REQUIRE(index);
    const auto parse = [&](std::string label) {
        const std::vector<Value> args{Value::of_int(1), Value::of_string(std::move(label))};
        LoneCall call(args);
        call.empty.enums.push_back({"Other", {"x"}, {"x"}, {0}, {}});
        call.empty.enums.push_back({"Room", {"hall", "kitchen", "living"}, {"hall", "KITCHEN", "living room"}, {0, 1, 2}, {}});
        Value v = builtins::at(*index).evaluate(call);
        CHECK(call.fault.empty());
        return v;
    };
    const Value kitchen = parse("KITCHEN");
    CHECK(kitchen.kind == Kind::enumeration);
    CHECK(kitchen.ref == 1);
    CHECK(kitchen.member == 1);
    CHECK(parse("living room").member == 2);
    CHECK(parse("hall").member == 0);
    CHECK(parse("kitchen").kind == Kind::none);   // the member's name is not its label
    CHECK(parse("Hall").kind == Kind::none);
    CHECK(parse("x").kind == Kind::none);         // another enum's label
    CHECK(parse("").kind == Kind::none);
}

}  // namespace ethos::test
