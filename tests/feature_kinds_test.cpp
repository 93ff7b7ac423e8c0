// The registry of feature kinds and transforms (engine/knowledge/feature_kinds.hpp): its names
// are unique and each is documented in docs/language.md exactly as the registry says.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "engine/knowledge/feature_kinds.hpp"
#include "golden.hpp"

namespace ethos::kb {
namespace {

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
    CHECK(listed(kind_names()) == "categorical, numeric and ignored");
    CHECK(listed(transform_names()) == "raw, minmax and yeo_johnson");
    CHECK(kinds_with_transforms() == "numeric");
    CHECK(pinnable_transforms() == "minmax and yeo_johnson");
    CHECK(listed({}) == "");
    CHECK(listed({"a"}) == "a");
}

}  // namespace ethos::kb
