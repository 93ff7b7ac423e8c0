// Hostile input through the public API: handles are public structs, so a caller can write any
// field of one; values and characters come from a robot's stack. Each is refused with a sentence
// naming what is wrong, and nothing is written out of bounds, thrown or silently taken.
#include <cmath>
#include <limits>

#include "ethos/service.hpp"
#include "support.hpp"

namespace ethos::api_test {
namespace {

// A small governor with one input of every kind the handles reach: a record, a list of an
// enumeration, an int, a number, a string, and two enumerations named alike in two modules (a
// type is not written qualified: each module declares the input of its own).
const char* const root_text = R"(import std.psrb;
import "sky_a.policy" as a;
import "sky_b.policy" as b;

enum Mood { calm, upset }
record Note { text: string, mood: Mood }

input note: Note?;
input moods: list<Mood>;
input count: int;
input level: number;
input name: string;

behaviour act "ACT";

traits {
    wellbeing: number in [0, 10];
    autonomy: int in [0, 10];
    risk_propensity: number in [0, 10];
}

character middling { wellbeing: 5; autonomy: 5; risk_propensity: 5; }

value autonomy { trait: autonomy; utility: 0.5; }
value wellbeing { trait: wellbeing; utility: 0.5; }

def the_risk: number = 0.0;

knowledge cases {
    source: "no_such_cases.csv";
    label: "ok";
    intention: "why";
    k: 1;
    weight: 1.0;
    partition: "action";
    feature action: categorical = candidate;
}

governor hostile {
    values: [autonomy, wellbeing];
    positive_threshold: t_positive;
    negative_threshold: t_negative;
    risk: the_risk;
    risk_threshold: risk_threshold(traits.risk_propensity);
    knowledge: cases;
    explanations: plain;
}
)";

Policy hostile_policy(const std::string& text = root_text) {
    LoadOptions options;
    options.require_knowledge = false;   // decisions from the rules alone; no case file is needed
    Loaded<Policy> loaded = Policy::load({Source{"hostile.policy", text}, Source{"sky_a.policy", "enum Weather { sun, rain }\ninput here: Weather;\n"},
                                          Source{"sky_b.policy", "enum Weather { sun, snow }\ninput there: Weather;\n"}},
                                         options);
    REQUIRE_MESSAGE(loaded, loaded.text());
    return *loaded.value;
}

const Policy& policy() {
    static const Policy p = hostile_policy();
    return p;
}

void fill(const Policy& p, Blackboard& bb) {
    must_ok(bb.clear(must(p.input("note"))));
    const Input moods = must(p.input("moods"));
    const Member calm = must(p.member(moods, "calm"));
    must_ok(bb.set(moods, std::span<const Member>(&calm, 1)));
    must_ok(bb.set(must(p.input("count")), 3));
    must_ok(bb.set(must(p.input("level")), 0.5));
    must_ok(bb.set(must(p.input("name")), "Ada"));
    const Input here = must(p.input("here")), there = must(p.input("there"));
    must_ok(bb.set(here, must(p.member(here, "sun"))));
    must_ok(bb.set(there, must(p.member(there, "snow"))));
}

}  // namespace

// Every field of an Input the library reads is checked against what the policy itself resolves,
// before any is used to index the program or the blackboard's slots.
TEST_CASE("api hostile: a corrupted Input is refused, field by field, by set, clear and member") {
    const Policy& p = policy();
    Blackboard bb(p);
    const Input count = must(p.input("count")), text = must(p.input("note.text")), moods = must(p.input("moods"));

    Input h = count;
    h.input = 1000;   // once std::out_of_range from Blackboard::set
    CHECK(error_of(bb.set(h, 1)) == "blackboard: the input handle is corrupt: its `input` is 1000, but the policy has 7 inputs");
    CHECK(error_of(bb.clear(h)) == "blackboard: the input handle is corrupt: its `input` is 1000, but the policy has 7 inputs");
    CHECK(error_of(p.member(h, "calm")) == "the input handle is corrupt: its `input` is 1000, but the policy has 7 inputs");

    h = text;
    h.path[0] = 7;   // once std::out_of_range
    CHECK(error_of(bb.set(h, "hi")) == "blackboard: the input handle of `note` is corrupt: its `path[0]` is 7, but a Note has 2 fields");
    h = count;
    h.depth = 1;     // a path below an int
    CHECK(error_of(bb.set(h, 1)) == "blackboard: the input handle of `count` is corrupt: its `path[0]` is 0, but `count` is an int, which has no fields");
    h = text;
    h.depth = 200;   // past the six levels of `path`
    CHECK(error_of(bb.set(h, "hi")) == "blackboard: the input handle of `note` is corrupt: its `depth` is 200, more than the 6 levels its `path` holds");

    h = count;
    h.leaf = 4000000000u;   // once a write far past the blackboard's slots: SIGSEGV
    CHECK(error_of(bb.set(h, 1)) == "blackboard: the input handle of `count` is corrupt: its `leaf` is 4000000000, not 3");
    CHECK(error_of(bb.set(h, 2.5)) == "blackboard: the input handle of `count` is corrupt: its `leaf` is 4000000000, not 3");
    h = count;
    h.leaves = 4000000000u;
    CHECK(error_of(bb.set(h, 1)) == "blackboard: the input handle of `count` is corrupt: its `leaves` is 4000000000, not 1");
    h = moods;   // a list: the same slots, the same check
    h.leaves = 1u << 30;
    const std::int64_t ints[] = {1};
    CHECK(error_of(bb.set(h, std::span<const std::int64_t>(ints))) ==
          "blackboard: the input handle of `moods` is corrupt: its `leaves` is 1073741824, not 1");
    h = moods;
    h.leaf = 99;
    CHECK(error_of(bb.set(h, std::span<const Member>())) == "blackboard: the input handle of `moods` is corrupt: its `leaf` is 99, not 2");

    h = count;
    h.type = Input::Type::string;
    CHECK(error_of(bb.set(h, 1)) == "blackboard: the input handle of `count` is corrupt: its `type` is 3, not 1");
    h = count;
    h.optional = true;
    CHECK(error_of(bb.clear(h)) == "blackboard: the input handle of `count` is corrupt: its `optional` is true, not false");
    h = count;
    h.enumeration = 0;   // member() would otherwise resolve a Mood for an int
    CHECK(error_of(p.member(h, "calm")) == "the input handle of `count` is corrupt: its `enumeration` is 0, not Input::none");
    h = moods;
    h.enumeration = Input::none;
    CHECK(error_of(p.member(h, "calm")) == "the input handle of `moods` is corrupt: its `enumeration` is 4294967295, not 0");

    // Nothing was written: the blackboard still waits for every input it waited for.
    CHECK(error_of(bb.complete()) == "blackboard.moods: no value was set (expected list<Mood>)");
    must_ok(bb.set(count, 1));
}

TEST_CASE("api hostile: a corrupted Member is refused, and one of another enumeration is named with it") {
    const Policy& p = policy();
    Blackboard bb(p);
    const Input mood = must(p.input("note.mood")), moods = must(p.input("moods")), here = must(p.input("here")),
                there = must(p.input("there"));
    Member m = must(p.member(mood, "upset"));
    m.index = 9;   // once "expected a Mood, got a member of Mood"
    CHECK(error_of(bb.set(mood, m)) == "blackboard.note.mood: the member handle is corrupt: its `index` is 9, but Mood has 2 members");
    CHECK(error_of(bb.set(moods, std::span<const Member>(&m, 1))) ==
          "blackboard.moods: [0]: the member handle is corrupt: its `index` is 9, but Mood has 2 members");
    m.enumeration = 77;   // the policy has fewer (its own three, and std.psrb's)
    CHECK(error_of(bb.set(mood, m)).starts_with("blackboard.note.mood: the member handle is corrupt: its `enumeration` is 77, but the policy has "));

    // Another enumeration: named, in a list as in a scalar.
    const Member sun = must(p.member(here, "sun"));
    CHECK(error_of(bb.set(mood, sun)) == "blackboard.note.mood: expected a Mood, got `sun`, a member of Weather");
    CHECK(error_of(bb.set(moods, std::span<const Member>(&sun, 1))) == "blackboard.moods: [0]: expected a Mood, got `sun`, a member of Weather");
    // Two enumerations of one name, from two modules: where each is declared tells them apart.
    CHECK(error_of(bb.set(there, sun)) ==
          "blackboard.there: expected a Weather, got `sun`, a member of the other enumeration named Weather (declared at sky_a.policy:1:6; "
          "this input's is declared at sky_b.policy:1:6)");
    must_ok(bb.set(here, sun));
}

// A Character is a public struct too: its values are checked by decide as Policy::character
// checks them, not only their count.
TEST_CASE("api hostile: a Character with a trait outside its range, NaN or not whole is refused by decide") {
    const Policy& p = policy();
    Blackboard bb(p);
    fill(p, bb);
    Decider d(p);
    const Behaviour act[] = {must(p.behaviour("act"))};
    must_ok(d.decide(bb, act, must(p.character("middling"))));
    CHECK(error_of(d.decide(bb, act, Character{"wild", {11, 5, 5}})) == "character `wild`: trait `wellbeing`: 11 is outside its range [0, 10]");
    CHECK(error_of(d.decide(bb, act, Character{"wild", {5, 5, -0.5}})) ==
          "character `wild`: trait `risk_propensity`: -0.5 is outside its range [0, 10]");
    CHECK(error_of(d.decide(bb, act, Character{"wild", {std::nan(""), 5, 5}})) == "character `wild`: trait `wellbeing`: expected a number, got NaN");
    CHECK(error_of(d.decide(bb, act, Character{"wild", {5, 2.5, 5}})) == "character `wild`: trait `autonomy`: 2.5 is not a whole number");
    // The same rule, by the same words, when the character is built from values or read from a request.
    const double traits[] = {5, 2.5, 5};
    CHECK(error_of(p.character(traits)) == "trait `autonomy`: 2.5 is not a whole number");
    json request = {{"character", {{"wellbeing", 5}, {"autonomy", 2.5}, {"risk_propensity", 5}}},
                    {"candidates", {"act"}},
                    {"blackboard", {{"note", nullptr}, {"moods", json::array()}, {"count", 1}, {"level", 0.5}, {"name", "Ada"}, {"here", "sun"}, {"there", "snow"}}}};
    CHECK(error_of(read_request(p, request)) == "character.autonomy: 2.5 is not a whole number");
}

// Strings reach the governor's values (explanations, JSON); they are held to the strict UTF-8 of
// policy files, case files and requests.
TEST_CASE("api hostile: Blackboard::set with a string that is not strict UTF-8, or holds a NUL byte, is refused") {
    const Policy& p = policy();
    Blackboard bb(p);
    fill(p, bb);
    const Input name = must(p.input("name"));
    CHECK(error_of(bb.set(name, std::string_view("A\0a", 3))) ==
          "blackboard.name: expected text in strict UTF-8 without NUL bytes, but the string has a NUL byte at byte 1");
    CHECK(error_of(bb.complete()) == "blackboard.name: its last value was refused (expected string)");
    CHECK(error_of(bb.set(name, "caf\xC3")) ==
          "blackboard.name: expected text in strict UTF-8 without NUL bytes, but the string has invalid UTF-8 byte 0xC3 at byte 3");
    CHECK(error_of(bb.set(name, "\xED\xA0\x80")) ==
          "blackboard.name: expected text in strict UTF-8 without NUL bytes, but the string has a UTF-16 surrogate (U+D800 to U+DFFF) encoded "
          "in UTF-8 at byte 0");
    CHECK(error_of(bb.set(must(p.input("note.text")), "\xC0\xAF")) ==
          "blackboard.note.text: expected text in strict UTF-8 without NUL bytes, but the string has an overlong UTF-8 encoding at byte 0");
    must_ok(bb.set(name, "café"));
    must_ok(bb.clear(must(p.input("note"))));   // the refused field is gone with its record
    must_ok(bb.complete());
    // A request: JSON text may carry a NUL as \u0000, and a json built in C++ any bytes.
    const std::string text = R"({"character": "middling", "candidates": ["act"], "blackboard": {"note": null, "moods": [], "count": 1,
        "level": 0.5, "name": "A\u0000", "here": "sun", "there": "snow"}})";
    CHECK(error_of(parse_request(p, text)) == "blackboard.name: expected text in strict UTF-8 without NUL bytes, but the string has a NUL byte at byte 1");
    json built = json::parse(text);
    built["blackboard"]["name"] = "\xFF";
    CHECK(error_of(read_request(p, built)) == "blackboard.name: expected text in strict UTF-8 without NUL bytes, but the string has invalid UTF-8 byte 0xFF at byte 0");
    built["blackboard"]["note"] = {{"text", "\xFF"}, {"mood", "calm"}};
    built["blackboard"]["name"] = "Ada";
    CHECK(error_of(read_request(p, built)) == "blackboard.note.text: expected text in strict UTF-8 without NUL bytes, but the string has invalid UTF-8 byte 0xFF at byte 0");
}

// An int without a range: every way a request may write one past 64 bits is refused, never
// taken as the nearest int.
TEST_CASE("api hostile: an int below or above 64 bits, NaN, or a rounded double is refused by read_request, with why") {
    const Policy& p = policy();
    const std::string head = R"({"character": "middling", "candidates": ["act"], "blackboard": {"note": null, "moods": [], "level": 0.5,
        "name": "Ada", "here": "sun", "there": "snow", "count": )";
    const auto with = [&](const std::string& count) { return error_of(parse_request(p, head + count + "}}")); };
    // nlohmann reads an integer beyond 64 bits as the nearest double: -2^63 - 1 as -2^63.
    CHECK(with("-9223372036854775809") ==
          "blackboard.count: -9.223372036854776e+18 is too small for an integer (at least -9223372036854775808, the 64-bit minimum)");
    CHECK(with("-9.3e18") == "blackboard.count: -9.3e+18 is too small for an integer (at least -9223372036854775808, the 64-bit minimum)");
    CHECK(with("9.3e18") == "blackboard.count: 9.3e+18 is too large for an integer (at most 9223372036854775807)");
    CHECK(with("9223372036854775808") == "blackboard.count: 9223372036854775808 is too large for an integer (at most 9223372036854775807)");
    CHECK(with("18446744073709551616") == "blackboard.count: 1.8446744073709552e+19 is too large for an integer (at most 9223372036854775807)");
    // Past 2^53 a double does not hold every integer: 9007199254740993.0 would be read as …992.
    CHECK(with("9007199254740993.0") ==
          "blackboard.count: 9007199254740992 is not exact as an integer: a number with a fraction or an exponent holds every integer only below "
          "2^53 (9007199254740992); write it as an integer");
    CHECK(with("1e17") ==
          "blackboard.count: 1e+17 is not exact as an integer: a number with a fraction or an exponent holds every integer only below "
          "2^53 (9007199254740992); write it as an integer");
    CHECK(with("-9223372036854775808") == "<ok>");
    CHECK(with("9007199254740993") == "<ok>");
    CHECK(with("9007199254740991.0") == "<ok>");
    CHECK(with("-9007199254740991.0") == "<ok>");
    CHECK(with("1e3") == "<ok>");
    // A json built in C++ may hold NaN or infinity, which JSON text cannot: named, not shown as null.
    json built = json::parse(head + "1}}");
    built["blackboard"]["count"] = std::nan("");
    CHECK(error_of(read_request(p, built)) == "blackboard.count: expected an integer, got NaN");
    built["blackboard"]["count"] = -std::numeric_limits<double>::infinity();
    CHECK(error_of(read_request(p, built)) == "blackboard.count: expected an integer, got -inf");
    built["blackboard"]["count"] = 1;
    built["blackboard"]["level"] = std::nan("");
    CHECK(error_of(read_request(p, built)) == "blackboard.level: expected a finite number, got NaN");
    built["blackboard"]["level"] = 0.5;
    built["character"] = {{"wellbeing", std::nan("")}, {"autonomy", 5}, {"risk_propensity", 5}};
    CHECK(error_of(read_request(p, built)) == "character.wellbeing: expected a number, got NaN");
}

// An integer given for a number is checked against the range exactly, before it is rounded to
// the nearest double: 9223372036854775502 rounds to 2^63 (found by fuzz/blackboard.cpp).
TEST_CASE("api hostile: an integer for a number input is checked against its range exactly, not after rounding") {
    std::string text = root_text;
    const std::string plain = "input level: number;";
    REQUIRE(text.find(plain) != std::string::npos);
    text.replace(text.find(plain), plain.size(), "input level: number in [9223372036854775808.0, 1e19];");
    const Policy p = hostile_policy(text);
    const std::string head = R"({"character": "middling", "candidates": ["act"], "blackboard": {"note": null, "moods": [], "count": 1,
        "name": "Ada", "here": "sun", "there": "snow", "level": )";
    const auto with = [&](const std::string& level) { return error_of(parse_request(p, head + level + "}}")); };
    CHECK(with("9223372036854775502") == "blackboard.level: 9223372036854775502 is outside its range [9.223372036854776e+18, 1e+19]");
    CHECK(with("-1") == "blackboard.level: -1 is outside its range [9.223372036854776e+18, 1e+19]");
    CHECK(with("9223372036854775808") == "<ok>");
    CHECK(with("9223372036854775808.0") == "<ok>");
    CHECK(with("10000000000000000000") == "<ok>");
}

// read_request takes a json an embedder built: however deep it nests, nothing recurses along it
// further than the input's type (at most 96 levels, E0316) or 64 levels of a message.
TEST_CASE("api hostile: read_request of a json built 300,000 levels deep is refused, not a stack overflow") {
    const Policy& p = policy();
    json request = json::parse(R"({"character": "middling", "candidates": ["act"], "blackboard": {"note": null, "moods": [], "count": 1,
        "level": 0.5, "name": "Ada", "here": "sun", "there": "snow"}})");
    json deep = json::array();
    json* at = &deep;
    for (int i = 0; i < 300000; ++i) at = &at->emplace_back(json::array());
    request["blackboard"]["moods"] = std::move(deep);
    CHECK(error_of(read_request(p, request)) == "blackboard.moods[0]: expected a Mood (calm, upset), got a value nested more than 64 levels deep");
}

TEST_CASE("api hostile: request messages name the whole path, the other enumeration and an empty name") {
    const Policy& p = policy();
    json request = json::parse(R"({"character": "middling", "candidates": ["act"], "blackboard": {"note": null, "moods": [], "count": 1,
        "level": 0.5, "name": "Ada", "here": "sun", "there": "snow"}})");
    must(read_request(p, request));
    json r = request;
    r["character"] = {{"wellbeing", "high"}, {"autonomy", 5}, {"risk_propensity", 5}};
    CHECK(error_of(read_request(p, r)) == "character.wellbeing: expected a number, got \"high\"");
    r["character"] = {{"wellbeing", 5}, {"autonomy", 5}, {"risk_propensity", 5}, {"", 1}};
    CHECK(error_of(read_request(p, r)) == "character: there is no trait with an empty name");
    r["character"] = "";
    CHECK(error_of(read_request(p, r)) == "character: there is no character with an empty name; the policy has middling");
    r = request;
    r["blackboard"][""] = 1;
    CHECK(error_of(read_request(p, r)) == "blackboard: the policy has no input with an empty name");
    r = request;
    r["blackboard"]["note"] = {{"text", "hi"}, {"mood", "calm"}, {"", 1}};
    CHECK(error_of(read_request(p, r)) == "blackboard.note: a Note has no field with an empty name (its fields are text, mood)");
}

TEST_CASE("api hostile: handles by an empty name say so, not a pair of empty backticks") {
    const Policy& p = policy();
    CHECK(error_of(p.input("")) == "the policy has no input with an empty name; its inputs are note, moods, count, level, name, here, there");
    CHECK(error_of(p.input(".text")) == "the policy has no input with an empty name; its inputs are note, moods, count, level, name, here, there");
    CHECK(error_of(p.input("note.")) == "`note` is a Note, which has no field with an empty name; its fields are text, mood");
    CHECK(error_of(p.input("count.")) == "`count` is an int, which has no fields (no field with an empty name)");
    CHECK(error_of(p.member(must(p.input("moods")), "")) == "Mood has no member with an empty name; its members are calm, upset");
    CHECK(error_of(p.behaviour("")) == "the policy has no behaviour with an empty name; its behaviours are act");
    CHECK(error_of(p.character("")) == "there is no character with an empty name; the policy has middling");
}

// ServiceOptions::max_nesting bounds how deep nlohmann recurses over a line (parsing, copying,
// destroying): past 512 a hostile line could take the stack, so a larger value is refused.
TEST_CASE("api hostile: ServiceOptions::max_nesting above 512, or 0, is refused when the service starts") {
    ServiceOptions options;
    options.policies = {source_dir() / "tests" / "decide" / "door.policy"};
    options.max_nesting = 1000000;
    Loaded<Service> refused = Service::start(options);
    CHECK_FALSE(refused.ok());
    CHECK(refused.text() == "error: ServiceOptions::max_nesting is 1000000; it must be from 1 to 512, the deepest request ethos reads\n");
    options.max_nesting = 0;
    CHECK(Service::start(options).text() == "error: ServiceOptions::max_nesting is 0; it must be from 1 to 512, the deepest request ethos reads\n");
    options.max_nesting = 512;
    Loaded<Service> started = Service::start(options);
    REQUIRE_MESSAGE(started, started.text());
    Session session(*started.value);
    // At the ceiling a line 300,000 levels deep is refused before anything recurses over it.
    const std::string deep = R"({"jsonrpc": "2.0", "id": 1, "method": "ping", "params": )" + std::string(300000, '[') + std::string(300000, ']') + "}";
    CHECK(session.answer(deep) ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"the JSON nests arrays and objects more than 512 deep, the limit"}})j");
    // An id beyond 64 bits is read by nlohmann as a double: the answer says it is out of range.
    CHECK(session.answer(R"j({"jsonrpc": "2.0", "id": 18446744073709551616, "method": "ping"})j") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"id: 1.8446744073709552e+19 is outside the range of an integer id, -9223372036854775808 to 18446744073709551615; send a larger id as a string"}})j");
    CHECK(session.answer(R"j({"jsonrpc": "2.0", "id": -9223372036854775809, "method": "ping"})j") ==
          R"j({"jsonrpc":"2.0","id":null,"error":{"code":-32600,"message":"id: -9.223372036854776e+18 is outside the range of an integer id, -9223372036854775808 to 18446744073709551615; send a larger id as a string"}})j");
    CHECK(json::parse(session.answer(R"j({"jsonrpc": "2.0", "id": 18446744073709551615, "method": "ping"})j"))["id"] == 18446744073709551615u);
}

}  // namespace ethos::api_test
