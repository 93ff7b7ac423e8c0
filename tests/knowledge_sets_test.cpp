// Set-valued features (feature_kinds.hpp's `set`, the Jaccard distance): a small case file with
// hand-computed distances, read from CSV and JSON and searched by both methods; a null cell makes a
// case ineligible, `[]` is the empty set, a query is a set (order and repeats do not matter, an
// element no case has still counts); bad cells name their place. Then the tele-presence case base
// (the reference's data, skipped without it): its `other_resident_locations`, raw numerics, null
// categories, ineligible null numerics and features left out of a query.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/feature_kinds.hpp"
#include "engine/knowledge/retrieval.hpp"
#include "golden.hpp"
#include "tests/support/telepresence.hpp"
#include "tests/support/temp_dir.hpp"

namespace ethos::kb {
namespace {

struct Folder : test::TempDir {
    explicit Folder(const std::string& name) : TempDir("knowledge-sets-" + name) {}
    std::string write(const std::string& name, const std::string& text) const { return TempDir::write(name, text).string(); }
};

Schema set_schema() {
    Schema s;
    s.features.push_back(Feature{"rooms", Kind::set, Transform::raw, std::nullopt, std::nullopt});
    s.features.push_back(Feature{"x", Kind::numeric, Transform::raw, std::nullopt, std::nullopt});
    s.label_column = "label";
    s.intention_column = "intention";
    return s;
}

double unit_weight(double) { return 1.0; }

Value rooms(std::vector<std::string> xs) { return Value::of_set(std::move(xs)); }

std::vector<std::int64_t> ids(const Opinion& op) {
    std::vector<std::int64_t> out;
    for (const Neighbour& n : op.neighbours) out.push_back(n.case_id);
    return out;
}

std::vector<double> distances(const Opinion& op) {
    std::vector<double> out;
    for (const Neighbour& n : op.neighbours) out.push_back(n.distance);
    return out;
}

// Case 4's rooms are null (ineligible when the query carries them), case 3's the empty set.
const char* const small_csv = "case_id,rooms,x,label,intention\n"
                              "1,\"[\"\"a\"\",\"\"b\"\"]\",0,1,i1\n"
                              "2,\"[\"\"b\"\"]\",0,0,i2\n"
                              "3,[],0,1,i3\n"
                              "4,,0,0,i4\n"
                              "5,\"[\"\"c\"\",\"\"d\"\",\"\"e\"\", \"\"c\"\"]\",1,0,i5\n";
const char* const small_json = R"([{"case_id": 1, "rooms": ["a", "b"], "x": 0, "label": 1, "intention": "i1"},
{"case_id": 2, "rooms": ["b"], "x": 0, "label": 0, "intention": "i2"},
{"case_id": 3, "rooms": [], "x": 0, "label": 1, "intention": "i3"},
{"case_id": 4, "rooms": null, "x": 0, "label": 0, "intention": "i4"},
{"case_id": 5, "rooms": ["c", "d", "e", "c"], "x": 1, "label": 0, "intention": "i5"}])";

}  // namespace

TEST_CASE("knowledge sets: a set cell is read as a sorted set of strings, null as missing") {
    const KindEntry& s = entry(Kind::set);
    CHECK(s.coding == Coding::set);
    CHECK(s.metric == Metric::jaccard);
    const auto read = [&](Cell c) {
        auto r = s.read(c);
        if (!r) return "error: " + r.error().message;
        const Value& v = r.value().value;
        return v.tag == Value::Tag::missing ? std::string("missing") : fmt::format("{{{}}}", fmt::join(v.items, ","));
    };
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, R"(["b", "a", "b"])", {}}) == "{a,b}");
    CHECK(read(Cell{Cell::Tag::array, 0, 0, 0.0, "[]", {}}) == "{}");
    CHECK(read(Cell{Cell::Tag::null, 0, 0, 0.0, {}, {}}) == "missing");
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, "living", {}}) ==
          R"(error: expected a set, a JSON array of strings such as ["a", "b"], not "living")");
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, R"(["a", 2])", {}}) == "error: element 2 of the set is not a string: 2");
    CHECK(read(Cell{Cell::Tag::integer, 1, 0, 0.0, "1", {}}) ==
          R"(error: expected a set, a JSON array of strings such as ["a", "b"], not 1)");
}

TEST_CASE("knowledge sets: Jaccard distances on a small case base, hand-computed, from CSV and JSON by both methods") {
    Folder tmp("small");
    for (const std::string& path : {tmp.write("c.csv", small_csv), tmp.write("c.json", small_json)}) {
        auto loaded = load_case_base(path, set_schema());
        REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
        const CaseBase& base = loaded.value();
        CHECK(base.cases[3].features[0].tag == Value::Tag::missing);
        CHECK(base.cases[4].features[0].items == std::vector<std::string>{"c", "d", "e"});
        for (const Method method : {Method::brute_force, Method::kd_tree}) {
            INFO(path, " ", method == Method::kd_tree ? "kd-tree" : "brute force");
            const Retriever retriever(base, method);
            // {a, b}, given as [b, a, b]: case 1 at 0; case 2 {b}: 1 of 2 differs, 0.5; case 3 {}: 2/2;
            // case 4 is null, so ineligible; case 5 {c, d, e}: 5/5 plus |1 − 0| = 2.
            const Opinion ab = retriever.consult({rooms({"b", "a", "b"}), Value::of(0.0)}, unit_weight);
            CHECK(ab.subset_size == 4);
            CHECK(ids(ab) == std::vector<std::int64_t>{1, 2, 3});
            CHECK(distances(ab) == std::vector<double>{0.0, 0.5, 1.0});
            REQUIRE(ab.neighbours[1].terms.size() == 2);
            CHECK(ab.neighbours[1].terms[0].value == 0.5);
            CHECK(ab.neighbours[1].terms[1].value == 0.0);
            CHECK(ab.encoded_query[0].items == std::vector<std::string>{"a", "b"});
            // The empty set is at 0 from case 3's, at 1 from every other set.
            const Opinion empty = retriever.consult({rooms({}), Value::of(0.0)}, unit_weight);
            CHECK(ids(empty) == std::vector<std::int64_t>{3, 1, 2});
            CHECK(distances(empty) == std::vector<double>{0.0, 1.0, 1.0});
            // `z` is in no case's set but still counts: {a, z} to {a, b} shares 1 of 3, so 2/3.
            const Opinion az = retriever.consult({rooms({"z", "a"}), Value::of(0.0)}, unit_weight);
            CHECK(ids(az) == std::vector<std::int64_t>{1, 2, 3});
            CHECK(distances(az) == std::vector<double>{2.0 / 3.0, 1.0, 1.0});
            // Left out of the query (`none`): case 4 is eligible again, and x alone decides.
            const Opinion none = retriever.consult({Value::missing(), Value::of(1.0)}, unit_weight);
            CHECK(none.subset_size == 5);
            CHECK(ids(none) == std::vector<std::int64_t>{5, 1, 2});
            CHECK(distances(none) == std::vector<double>{0.0, 1.0, 1.0});
            // A query that is not a set (a text, a number) leaves the feature out, as `none` does.
            const Opinion odd = retriever.consult({Value::of(std::string("a")), Value::of(1.0)}, unit_weight);
            CHECK(odd.subset_size == 5);
            CHECK(odd.encoded_query[0].tag == Value::Tag::missing);
        }
    }
}

TEST_CASE("knowledge sets: a bad set cell names the file, line, column and field") {
    Folder tmp("bad");
    const std::string json = tmp.write("bad.json", R"([{"case_id": 1, "rooms": ["a", 2], "x": 0, "label": 1, "intention": "i"}])");
    auto from_json = load_case_base(json, set_schema());
    REQUIRE(!from_json.ok());
    CHECK(from_json.error().message == json + ":1:26: field 'rooms': element 2 of the set is not a string: 2");
    const std::string nested = tmp.write("nested.json", R"([{"case_id": 1, "rooms": [["a"]], "x": 0, "label": 1, "intention": "i"}])");
    auto from_nested = load_case_base(nested, set_schema());
    REQUIRE(!from_nested.ok());
    CHECK(from_nested.error().message == nested + ":1:26: field 'rooms': element 1 of the set is not a string: an array");
    const std::string text = tmp.write("text.json", R"([{"case_id": 1, "rooms": "a", "x": 0, "label": 1, "intention": "i"}])");
    auto from_text = load_case_base(text, set_schema());
    REQUIRE(!from_text.ok());
    CHECK(from_text.error().message ==
          text + R"(:1:26: field 'rooms': expected a set, a JSON array of strings such as ["a", "b"], not "a")");
    const std::string csv = tmp.write("bad.csv", "case_id,rooms,x,label,intention\n1,[],0,1,i\n2,hall,0,1,i\n");
    auto from_csv = load_case_base(csv, set_schema());
    REQUIRE(!from_csv.ok());
    CHECK(from_csv.error().message ==
          csv + R"(:3:3: field 'rooms': expected a set, a JSON array of strings such as ["a", "b"], not "hall")");
    // Only a set feature's cell may be an array: in a numeric one it is refused as before.
    const std::string numeric = tmp.write("numeric.json", R"([{"case_id": 1, "rooms": [], "x": [1], "label": 1, "intention": "i"}])");
    auto from_numeric = load_case_base(numeric, set_schema());
    REQUIRE(!from_numeric.ok());
    CHECK(from_numeric.error().message == numeric + ":1:35: field 'x': expected a number, a string or null, not an array");
}

namespace {

using test::need_telepresence;
using test::telepresence_case_base;
using test::telepresence_schema;

Value text(const char* t) { return Value::of(std::string(t)); }
Value flag(bool b) { return Value::of(std::string(b ? "true" : "false")); }

}  // namespace

TEST_CASE("knowledge sets: the tele-presence case base, with its set feature, raw numerics, null categories and omitted features") {
    if (!need_telepresence()) return;
    const Schema schema = telepresence_schema();
    auto loaded = load_case_base(telepresence_case_base().string(), schema);
    REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
    const CaseBase& base = loaded.value();
    CHECK(base.cases.size() == 117);
    // Null categories are categories, last (SPEC §7.2's codes).
    const auto names = [&](std::size_t f) {
        std::vector<std::string> out;
        for (const Value& v : base.categories[f]) out.push_back(v.text);
        return out;
    };
    CHECK(names(4) == std::vector<std::string>{"call", "go_backward", "go_forward", "go_right", "None"});
    CHECK(names(8) == std::vector<std::string>{"alone", "with_company", "None"});
    // The raw cases, read independently, for the expected distances.
    std::ifstream in(telepresence_case_base());
    const nlohmann::json raw = nlohmann::json::parse(in);
    REQUIRE(raw.size() == 117);
    const std::vector<Value> seeing_someone{text("stay"), text("living"), flag(true), text("CALLER_TYPE.FAMILY"), text("call"),
                                            flag(true), text("living"), flag(true), text("with_company"), flag(false),
                                            Value::missing(), Value::missing(), flag(true), Value::of_set({"living", "hall"}),
                                            Value::of(1.0), Value::of(1.0), Value::of(0.5), Value::of(-0.5), Value::missing(),
                                            Value::of(-0.5)};
    // The same query, but the character gives the caller no bias: caller_autonomy left out.
    std::vector<Value> no_caller = seeing_someone;
    no_caller[15] = Value::missing();
    // Nobody else seen: the set, the share of refusals and the others' privacy left out, so the
    // cases whose lists and numbers there are null are eligible again.
    std::vector<Value> alone = seeing_someone;
    alone[12] = flag(false);
    alone[13] = alone[14] = alone[19] = Value::missing();
    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        INFO((method == Method::kd_tree ? "kd-tree" : "brute force"));
        const Retriever retriever(base, method);
        for (const std::vector<Value>* query : std::initializer_list<const std::vector<Value>*>{&seeing_someone, &no_caller, &alone}) {
            const Opinion op = retriever.consult(*query, [](double d) { return d < 0.2 ? 5.0 : 1.0 / d; });
            // Eligible: action `stay`, and a value for every numeric and set feature the query carries.
            std::size_t eligible = 0;
            for (const auto& c : raw) {
                bool ok = c["action"] == "stay";
                for (std::size_t f = 13; f < schema.features.size(); ++f)
                    ok = ok && ((*query)[f].tag == Value::Tag::missing || !c[schema.features[f].name].is_null());
                eligible += ok ? 1 : 0;
            }
            CHECK(op.subset_size == eligible);
            // The 6 `stay` cases that see another resident (SPEC §7.1's nulls), and 9 more without.
            CHECK(eligible == (query == &alone ? 15u : 6u));
            REQUIRE(op.neighbours.size() == 3);
            for (const Neighbour& nb : op.neighbours) {
                const nlohmann::json* c = nullptr;
                for (const auto& x : raw)
                    if (x["case_id"] == nb.case_id) c = &x;
                REQUIRE(c != nullptr);
                std::map<std::size_t, double> terms;
                for (const Term& t : nb.terms) terms[t.feature] = t.value;
                if (query == &alone) {
                    CHECK(!terms.contains(13));
                    continue;
                }
                // The set term: {living, hall} against the case's list, by |A Δ B| / |A ∪ B|.
                std::set<std::string> a{"living", "hall"}, b;
                for (const auto& s : (*c)["other_resident_locations"]) b.insert(s.get<std::string>());
                std::size_t common = 0;
                for (const auto& s : a) common += b.count(s);
                const std::size_t all = a.size() + b.size() - common;
                CHECK(terms.at(13) == (all == 0 ? 0.0 : static_cast<double>(all - common) / static_cast<double>(all)));
                CHECK(terms.at(13) == 0.5);   // every such case has ["living"]
                // Raw numerics: the absolute difference of the values as they are.
                CHECK(terms.at(16) == std::abs((*c)["receiver_wellbeing"].get<double>() - 0.5));
                CHECK(terms.contains(15) == (query == &seeing_someone));
                CHECK(!terms.contains(18));   // worker_privacy: left out of both queries
                CHECK(!terms.contains(0));    // the partition is never summed
            }
        }
    }
}

}  // namespace ethos::kb
