// The registry of feature kinds and transforms (engine/knowledge/feature_kinds.hpp): its names
// are unique and each is documented in docs/language.md exactly as the registry says; and the
// boolean kind, read from CSV and JSON, coded and compared by the Hamming distance, with its
// missing values and its bad cells.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"
#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/feature_kinds.hpp"
#include "engine/knowledge/retrieval.hpp"
#include "golden.hpp"

namespace ethos::kb {
namespace {

namespace fs = std::filesystem;

// Writes return paths; a case file is opened by its name.
struct Folder : test::TempDir {
    explicit Folder(const std::string& name) : TempDir("feature-kinds-" + name) {}
    std::string write(const std::string& name, const std::string& text) const { return TempDir::write(name, text).string(); }
};

// The rows docs/language.md shows, as the registry gives them.
std::string query_column(const KindEntry& k) { return k.query.any ? "any type" : std::string(k.query_wants); }

std::string kind_table() {
    std::string out = "| kind | its query | how a case's value is read and compared |\n|---|---|---|\n";
    for (const KindEntry& k : kinds) out += fmt::format("| `{}` | {} | {} |\n", k.name, query_column(k), k.doc);
    return out;
}

std::string transform_table() {
    std::string out = "| transform | parameters | what it does |\n|---|---|---|\n";
    for (const TransformEntry& t : transforms) {
        std::vector<std::string> params;
        for (std::size_t i = 0; i < t.param_count; ++i) params.push_back(fmt::format("`{}`", t.params[i]));
        out += fmt::format("| `{}` | {} | {} |\n", t.name, params.empty() ? "none" : fmt::format("{}", fmt::join(params, ", ")), t.doc);
    }
    return out;
}

}  // namespace

TEST_CASE("feature kinds: every kind and transform has a unique name and a line of documentation") {
    std::set<std::string_view> names;
    for (const KindEntry& k : kinds) {
        INFO("kind ", std::string(k.name));
        CHECK(!k.name.empty());
        CHECK(!k.doc.empty());
        CHECK(names.insert(k.name).second);
        CHECK(kind_named(k.name) == k.kind);
        CHECK((k.query.any || !k.query_code.empty()));   // a query of the wrong type has a diagnostic
        CHECK((k.query.any || !k.query_wants.empty()));
        CHECK(k.doc.find('|') == std::string_view::npos);   // it sits in a Markdown table
        CHECK((k.coding == Coding::own) == (k.code != nullptr));   // an own-coded kind codes its values
    }
    std::set<std::string_view> transform_seen;
    for (const TransformEntry& t : transforms) {
        INFO("transform ", std::string(t.name));
        CHECK(!t.name.empty());
        CHECK(!t.doc.empty());
        CHECK(transform_seen.insert(t.name).second);
        CHECK(transform_named(t.name) == t.transform);
        CHECK(t.param_count <= t.params.size());
        for (std::size_t i = 0; i < t.param_count; ++i) CHECK(!t.params[i].empty());
        CHECK(t.doc.find('|') == std::string_view::npos);
    }
    CHECK(!kind_named("numerical"));
    CHECK(!transform_named("min_max"));
}

TEST_CASE("feature kinds: docs/language.md lists the kinds and transforms exactly as the registry has them") {
    const std::string page = test::read_file(test::source_dir() / "docs" / "language.md");
    CHECK_MESSAGE(page.find(kind_table()) != std::string::npos, "docs/language.md's table of kinds should read:\n", kind_table());
    CHECK_MESSAGE(page.find(transform_table()) != std::string::npos,
                  "docs/language.md's table of transforms should read:\n", transform_table());
    std::vector<std::string> quoted;
    for (const KindEntry& k : kinds) quoted.push_back(fmt::format("\"{}\"", k.name));
    const std::string grammar = fmt::format("kind        = {} ;", fmt::join(quoted, " | "));
    CHECK_MESSAGE(page.find(grammar) != std::string::npos, "docs/language.md's grammar should read: ", grammar);
}

TEST_CASE("feature kinds: the names as the checker's messages list them") {
    CHECK(listed(kind_names()) == "categorical, numeric, ignored, boolean and set");
    CHECK(listed(transform_names()) == "raw, minmax and yeo_johnson");
    CHECK(kinds_with_transforms() == "numeric");
    CHECK(pinnable_transforms() == "minmax and yeo_johnson");
    CHECK(listed({}) == "");
    CHECK(listed({"a"}) == "a");
}

TEST_CASE("feature kinds: a boolean cell, read from each spelling, and its code") {
    const KindEntry& b = entry(Kind::boolean);
    const auto read = [&](Cell c) {
        auto r = b.read(c);
        return r ? (r.value().value.tag == Value::Tag::missing ? std::string("missing") : r.value().value.text)
                 : "error: " + r.error().message;
    };
    for (const char* t : {"true", "True", "TRUE"}) CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, t, {}}) == "true");
    for (const char* f : {"false", "False", "FALSE"}) CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, f, {}}) == "false");
    CHECK(read(Cell{Cell::Tag::boolean, 0, 0, 1.0, {}, {}}) == "true");
    CHECK(read(Cell{Cell::Tag::boolean, 0, 0, 0.0, {}, {}}) == "false");
    CHECK(read(Cell{Cell::Tag::null, 0, 0, 0.0, {}, {}}) == "missing");
    CHECK(read(Cell{Cell::Tag::absent, 0, 0, 0.0, {}, {}}) == "missing");
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, "yes", {}}) == "error: expected true or false, not \"yes\"");
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, "1", {}}) == "error: expected true or false, not \"1\"");
    CHECK(read(Cell{Cell::Tag::raw, 0, 0, 0.0, " true", {}}) == "error: expected true or false, not \" true\"");
    CHECK(read(Cell{Cell::Tag::integer, 1, 0, 0.0, "1", {}}) == "error: expected true or false, not 1");
    CHECK(read(Cell{Cell::Tag::text, 0, 0, 0.0, "true", {}}) == "error: expected true or false, not \"true\"");
    REQUIRE(static_cast<bool>(b.code));
    CHECK(b.code(Value::of(std::string("true"))) == 1.0);
    CHECK(b.code(Value::of(std::string("false"))) == 0.0);
    CHECK(!b.code(Value::of(std::string("maybe"))));
    CHECK(!b.code(Value::of(1.0)));
    CHECK(!b.code(Value::missing()));
}

namespace {

Schema boolean_schema() {
    Schema s;
    s.features.push_back(Feature{"asked", Kind::boolean, Transform::raw, std::nullopt, std::nullopt});
    s.features.push_back(Feature{"x", Kind::numeric, Transform::raw, std::nullopt, std::nullopt});
    s.features.push_back(Feature{"night", Kind::boolean, Transform::raw, std::nullopt, std::nullopt});
    s.label_column = "label";
    s.intention_column = "intention";
    return s;
}

double unit_weight(double) { return 1.0; }

Value b(bool v) { return Value::of(std::string(v ? "true" : "false")); }

}  // namespace

TEST_CASE("feature kinds: boolean features in CSV and JSON give the Hamming distance, with both methods") {
    Folder tmp("hamming");
    const std::string csv = tmp.write("c.csv",
                                      "case_id,asked,x,night,label,intention\n"
                                      "1,true,0.5,false,1,a\n"
                                      "2,False,0.5,TRUE,0,b\n"
                                      "3,,0.25,true,1,c\n"
                                      "4,TRUE,0.5,,0,d\n");
    const std::string json = tmp.write("c.json",
                                       R"([{"case_id": 1, "asked": true, "x": 0.5, "night": false, "label": 1, "intention": "a"},
{"case_id": 2, "asked": false, "x": 0.5, "night": true, "label": 0, "intention": "b"},
{"case_id": 3, "asked": null, "x": 0.25, "night": true, "label": 1, "intention": "c"},
{"case_id": 4, "asked": true, "x": 0.5, "night": null, "label": 0, "intention": "d"}])");
    for (const std::string& path : {csv, json}) {
        auto loaded = load_case_base(path, boolean_schema());
        REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
        const CaseBase& base = loaded.value();
        CHECK(base.cases[0].features[0].text == "true");
        CHECK(base.cases[1].features[0].text == "false");
        CHECK(base.cases[2].features[0].tag == Value::Tag::missing);
        for (const Method method : {Method::brute_force, Method::kd_tree}) {
            INFO(path, " ", method == Method::kd_tree ? "kd-tree" : "brute force");
            const Retriever retriever(base, method);
            // Both booleans carried: cases 3 and 4 lack one, so only 1 and 2 are eligible.
            const Opinion both = retriever.consult({b(true), Value::of(0.5), b(true)}, unit_weight);
            CHECK(both.subset_size == 2);
            REQUIRE(both.neighbours.size() == 2);
            CHECK(both.neighbours[0].case_id == 1);   // asked equal, night differs: 1 (tie with 2, file order)
            CHECK(both.neighbours[0].distance == 1.0);
            REQUIRE(both.neighbours[0].terms.size() == 3);
            CHECK(both.neighbours[0].terms[0].value == 0.0);
            CHECK(both.neighbours[0].terms[2].value == 1.0);
            CHECK(both.neighbours[1].case_id == 2);   // asked differs, night equal: 1
            CHECK(both.neighbours[1].terms[0].value == 1.0);
            CHECK(both.neighbours[1].terms[2].value == 0.0);
            CHECK(both.encoded_query[0].number == 1.0);
            CHECK(both.encoded_query[2].number == 1.0);
            // A query of `none` for `asked` leaves it out: case 3 is eligible, and nearest.
            const Opinion some = retriever.consult({Value::missing(), Value::of(0.25), b(true)}, unit_weight);
            CHECK(some.subset_size == 3);
            REQUIRE(!some.neighbours.empty());
            CHECK(some.neighbours[0].case_id == 3);
            CHECK(some.neighbours[0].distance == 0.0);
            CHECK(some.neighbours[0].terms.size() == 2);
            // A value the kind cannot code is left out as a `none` is.
            const Opinion odd = retriever.consult({Value::of(std::string("maybe")), Value::of(0.5), b(false)}, unit_weight);
            CHECK(odd.subset_size == 3);
            CHECK(odd.encoded_query[0].tag == Value::Tag::missing);
        }
    }
}

TEST_CASE("feature kinds: brute force and kd-tree agree on random case bases with boolean features") {
    Folder tmp("random");
    std::mt19937 rng(20261222);
    std::uniform_int_distribution<int> coin(0, 1);
    std::uniform_int_distribution<int> six(0, 5);
    std::string text = "case_id,asked,x,night,label,intention\n";
    for (int i = 1; i <= 400; ++i) {
        const auto spelled = [&](int roll) { return roll == 0 ? "" : roll < 3 ? "true" : "false"; };
        text += fmt::format("{},{},{},{},{},i{}\n", i, spelled(six(rng)), six(rng) * 0.25, spelled(six(rng)), coin(rng), six(rng));
    }
    auto loaded = load_case_base(tmp.write("r.csv", text), boolean_schema());
    REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
    const Retriever brute(loaded.value(), Method::brute_force), tree(loaded.value(), Method::kd_tree);
    for (int q = 0; q < 200; ++q) {
        const auto maybe = [&] { return six(rng) == 0 ? Value::missing() : b(coin(rng) == 1); };
        const std::vector<Value> query{maybe(), Value::of(six(rng) * 0.2), maybe()};
        const Opinion x = brute.consult(query, unit_weight), y = tree.consult(query, unit_weight);
        REQUIRE(x.neighbours.size() == y.neighbours.size());
        CHECK(x.opinion == y.opinion);
        for (std::size_t i = 0; i < x.neighbours.size(); ++i) {
            CHECK(x.neighbours[i].case_id == y.neighbours[i].case_id);
            CHECK(x.neighbours[i].distance == y.neighbours[i].distance);
        }
    }
}

TEST_CASE("feature kinds: a bad boolean cell names the file, line, column and field") {
    Folder tmp("bad");
    const std::string csv = tmp.write("bad.csv", "case_id,asked,x,night,label,intention\n1,true,1,false,1,a\n2,yes,1,true,0,b\n");
    auto from_csv = load_case_base(csv, boolean_schema());
    REQUIRE(!from_csv.ok());
    CHECK(from_csv.error().message == csv + ":3:3: field 'asked': expected true or false, not \"yes\"");
    const std::string json = tmp.write("bad.json", "[{\"case_id\": 1, \"asked\": true, \"x\": 1, \"night\": 1, \"label\": 1, \"intention\": \"a\"}]");
    auto from_json = load_case_base(json, boolean_schema());
    REQUIRE(!from_json.ok());
    CHECK(from_json.error().message == json + ":1:49: field 'night': expected true or false, not 1");
    const std::string quoted = tmp.write("quoted.json", "[{\"case_id\": 1, \"asked\": \"true\", \"x\": 1, \"night\": false, \"label\": 1, \"intention\": \"a\"}]");
    auto from_quoted = load_case_base(quoted, boolean_schema());
    REQUIRE(!from_quoted.ok());
    CHECK(from_quoted.error().message == quoted + ":1:26: field 'asked': expected true or false, not \"true\"");
    Schema pinned = boolean_schema();
    pinned.features[0].pinned = std::array<double, 3>{0.0, 1.0, 0.0};
    auto refused = load_case_base(csv, pinned);
    REQUIRE(!refused.ok());
    CHECK(refused.error().message == csv + ": feature 'asked': only minmax and yeo_johnson transforms can be pinned");
}

}  // namespace ethos::kb
