// The registry of neighbour selections (engine/knowledge/selection.hpp): its names, its table in
// docs/language.md, each rule on hand-made rankings, both on a small case base by both search
// methods with a query's own k; then the tele-presence reference (skipped without its data): with
// `distance_groups` every neighbour list of its traces is the reference's, ids and order, while
// the k nearest differ in the lists where its loop keeps fewer than k.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/retrieval.hpp"
#include "engine/knowledge/selection.hpp"
#include "golden.hpp"
#include "tests/support/telepresence.hpp"
#include "tests/support/temp_dir.hpp"

namespace ethos::kb {
namespace {

std::size_t keep(Selection s, std::vector<double> ranked, std::size_t k) { return entry(s).keep(ranked, k); }

std::vector<std::int64_t> ids(const Opinion& op) {
    std::vector<std::int64_t> out;
    for (const Neighbour& n : op.neighbours) out.push_back(n.case_id);
    return out;
}

double unit_weight(double) { return 1.0; }

}  // namespace

TEST_CASE("selection: every neighbour selection has a unique name and a line of documentation") {
    std::set<std::string_view> names;
    std::size_t i = 0;
    for (const SelectionEntry& e : selections()) {
        INFO("selection ", std::string(e.name));
        CHECK(static_cast<std::size_t>(e.selection) == i++);   // entry(s) indexes the table
        CHECK(names.insert(e.name).second);
        CHECK(selection_named(e.name) == e.selection);
        CHECK(!e.doc.empty());
        CHECK(e.doc.find('|') == std::string_view::npos);   // it sits in a Markdown table
    }
    CHECK(!selection_named("k_nearest"));
    CHECK(listed(selection_names()) == "nearest and distance_groups");
}

TEST_CASE("selection: docs/language.md lists the selections exactly as the registry has them") {
    std::string table = "| selection | the neighbours |\n|---|---|\n";
    for (const SelectionEntry& e : selections()) table += fmt::format("| `{}` | {} |\n", e.name, e.doc);
    const std::string page = test::read_file(test::source_dir() / "docs" / "language.md");
    CHECK_MESSAGE(page.find(table) != std::string::npos, "docs/language.md's table of selections should read:\n", table);
}

TEST_CASE("selection: the k nearest, and whole distance groups while fewer than the groups left") {
    CHECK(keep(Selection::nearest, {0, 1, 2, 3}, 3) == 3);
    CHECK(keep(Selection::nearest, {0}, 3) == 1);
    CHECK(keep(Selection::nearest, {}, 3) == 0);
    CHECK(!entry(Selection::nearest).needs_all);
    CHECK(entry(Selection::distance_groups).needs_all);
    // Three groups of one: after two, the one group left is not more than the two kept.
    CHECK(keep(Selection::distance_groups, {0, 1, 2}, 3) == 2);
    // Four groups: {0, 0} then {1}; the third is never needed.
    CHECK(keep(Selection::distance_groups, {0, 0, 1, 2, 3}, 3) == 3);
    // Two groups: {0, 0}, then 2 kept is not fewer than the 1 group left.
    CHECK(keep(Selection::distance_groups, {0, 0, 1}, 3) == 2);
    CHECK(keep(Selection::distance_groups, {0, 1, 1, 1, 1}, 3) == 1);
    // One group is cut at k, in file order.
    CHECK(keep(Selection::distance_groups, {0, 0, 0, 0}, 3) == 3);
    CHECK(keep(Selection::distance_groups, {0, 1, 2, 3, 4, 5}, 3) == 3);
    CHECK(keep(Selection::distance_groups, {0, 1, 2, 3, 4, 5}, 1) == 1);
    CHECK(keep(Selection::distance_groups, {}, 3) == 0);
    // A NaN equals nothing, so each is a group of its own.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(keep(Selection::distance_groups, {nan, nan}, 3) == 1);
    CHECK(keep(Selection::distance_groups, {0, nan, nan}, 3) == 2);
}

TEST_CASE("selection: on a small case base, by both methods, with the schema's k and a query's own") {
    test::TempDir tmp("selection-small");
    // From x = 0: cases 1 and 2 at 0, cases 3, 4 and 5 at 1, case 6 at 2: three groups.
    const std::string path = tmp.write("c.csv", "case_id,x,label,intention\n1,0,1,a\n2,0,0,b\n3,1,1,c\n4,1,1,d\n5,-1,0,e\n6,2,1,f\n").string();
    Schema schema;
    schema.features.push_back(Feature{"x", Kind::numeric, Transform::raw, std::nullopt, std::nullopt});
    schema.label_column = "label";
    schema.intention_column = "intention";
    for (const Selection selection : {Selection::nearest, Selection::distance_groups}) {
        schema.selection = selection;
        auto loaded = load_case_base(path, schema);
        REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
        for (const Method method : {Method::brute_force, Method::kd_tree}) {
            INFO(entry(selection).name, " ", method == Method::kd_tree ? "kd-tree" : "brute force");
            const Retriever retriever(loaded.value(), method);
            const Opinion three = retriever.consult({Value::of(0.0)}, unit_weight);
            const Opinion one = retriever.consult({Value::of(0.0)}, unit_weight, 1);
            const Opinion five = retriever.consult({Value::of(0.0)}, unit_weight, 5);
            if (selection == Selection::nearest) {
                CHECK(ids(three) == std::vector<std::int64_t>{1, 2, 3});
                CHECK(three.opinion == 1);   // 2 votes to 1
                CHECK(ids(one) == std::vector<std::int64_t>{1});
                CHECK(ids(five) == std::vector<std::int64_t>{1, 2, 3, 4, 5});
            } else {
                // {1, 2} is kept, and then 2 kept is not fewer than the 2 groups left: a tie, accepted.
                CHECK(ids(three) == std::vector<std::int64_t>{1, 2});
                CHECK(three.votes[0] == 1.0);
                CHECK(three.votes[1] == 1.0);
                CHECK(three.opinion == 1);
                CHECK(ids(one) == std::vector<std::int64_t>{1});
                // k = 5: {1, 2}, then {3, 4, 5} (2 < 2 groups left fails first): still two.
                CHECK(ids(five) == std::vector<std::int64_t>{1, 2});
            }
        }
    }
}

namespace {

// A trace's query (its keys in query order, omitted features absent) as the schema's values.
std::vector<Value> query_of(const Schema& schema, const nlohmann::json& query) {
    std::vector<Value> out(schema.features.size(), Value::missing());
    for (std::size_t f = 0; f < schema.features.size(); ++f) {
        const auto it = query.find(schema.features[f].name);
        if (it == query.end() || it->is_null()) continue;
        if (it->is_boolean()) {
            out[f] = Value::of(std::string(it->get<bool>() ? "true" : "false"));
        } else if (it->is_string()) {
            out[f] = Value::of(it->get<std::string>());
        } else if (it->is_array()) {
            std::vector<std::string> xs;
            for (const auto& x : *it) xs.push_back(x.get<std::string>());
            out[f] = Value::of_set(std::move(xs));
        } else {
            out[f] = Value::of(it->get<double>());
        }
    }
    return out;
}

}  // namespace

TEST_CASE("selection: distance_groups gives every neighbour list of the tele-presence traces, and the k nearest do not") {
    if (!test::need_telepresence()) return;
    const std::filesystem::path traces = test::telepresence_reference() / "traces";
    Schema schema = test::telepresence_schema();
    std::size_t lists = 0, fewer = 0, nearest_differ = 0;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(traces))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() == 48);
    std::vector<CaseBase> bases;
    for (const Selection selection : {Selection::distance_groups, Selection::nearest}) {
        schema.selection = selection;
        auto loaded = load_case_base(test::telepresence_case_base().string(), schema);
        REQUIRE_MESSAGE(loaded.ok(), test::error_of(loaded));
        bases.push_back(std::move(loaded.value()));
    }
    const Retriever groups(bases[0], Method::kd_tree), nearest(bases[1], Method::kd_tree);
    const Retriever groups_scanned(bases[0], Method::brute_force);
    for (const auto& file : files) {
        std::ifstream in(file);
        const nlohmann::json trace = nlohmann::json::parse(in);
        for (const auto& decision : trace["decisions"])
            for (const auto& candidate : decision["candidates"]) {
                if (!candidate.contains("kb") || candidate["kb"].is_null()) continue;
                const nlohmann::json& kb = candidate["kb"];
                std::vector<std::int64_t> expected;
                for (const auto& n : kb["neighbours"]) expected.push_back(n["case_id"].get<std::int64_t>());
                const std::vector<Value> query = query_of(schema, kb["query"]);
                const Opinion op = groups.consult(query, test::telepresence_weight);
                INFO(file.filename().string(), " step ", decision["step"].get<int>(), " ", candidate["action"].get<std::string>());
                CHECK(ids(op) == expected);
                CHECK(ids(groups_scanned.consult(query, test::telepresence_weight)) == expected);
                CHECK(op.opinion == kb["opinion"].get<int>());
                ++lists;
                fewer += expected.size() < 3 ? 1 : 0;
                nearest_differ += ids(nearest.consult(query, test::telepresence_weight)) != expected ? 1 : 0;
            }
    }
    CHECK(lists == 2544);
    // The loop keeps fewer than 3 in 196 lists (144 of them in the script runs, the rest in the
    // probes), and exactly those differ from the 3 nearest: where it keeps 3, they are the nearest.
    CHECK(fewer == 196);
    CHECK(nearest_differ == 196);
}

}  // namespace ethos::kb
