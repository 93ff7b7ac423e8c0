// The checker's descriptors of the governor half (engine/checker/descriptors.hpp): what the
// compiler reads instead of the syntax, with every name resolved and every default applied.
#include <doctest/doctest.h>

#include "api/pipeline.hpp"
#include "golden.hpp"
#include "support/temp_dir.hpp"

namespace ethos {
namespace {

const check::CheckedProgram& only(const pipeline::Checked& c) {
    REQUIRE_MESSAGE(c.ok(), "the program does not check");
    REQUIRE(c.programs.size() == 1);
    return c.programs[0];
}

std::string name(const check::CheckedProgram& p, std::uint32_t symbol) { return p.symbols.at(symbol).name; }

}  // namespace

TEST_CASE("descriptors: the reference governor, resolved") {
    const pipeline::Checked c = pipeline::check(pipeline::root((test::source_dir() / "tests" / "reference" / "reference.policy").string()));
    const check::CheckedProgram& p = only(c);

    REQUIRE(p.traits.size() == 3);
    CHECK(p.traits[0].name == "wellbeing");
    CHECK(p.traits[2].name == "risk_propensity");
    CHECK(p.traits[1].lo == 0.0);
    CHECK(p.traits[1].hi == 10.0);
    CHECK_FALSE(p.traits[1].integer);

    REQUIRE(p.rules.size() >= 3);
    for (std::size_t i = 1; i < p.rules.size(); ++i) CHECK(p.rules[i - 1].id < p.rules[i].id);
    CHECK(p.rules[0].id == 1);
    CHECK(p.rules[0].require);
    REQUIRE(p.rules[0].listed.size() == 1);
    CHECK(name(p, p.rules[0].listed[0]) == "snooze");

    REQUIRE(p.governors.size() == 1);
    const check::GovernorInfo& g = p.governors[0];
    CHECK(name(p, g.symbol) == "reference_governor");
    REQUIRE(g.values.size() == 2);
    CHECK(name(p, g.values[0].symbol) == "autonomy");   // the governor's order, not the declarations'
    CHECK(p.traits[g.values[0].trait].name == "autonomy");
    CHECK(p.traits[g.values[1].trait].name == "wellbeing");
    CHECK(name(p, g.positive_threshold) == "t_positive");
    CHECK(name(p, g.negative_threshold) == "t_negative");
    REQUIRE(g.prefer.size() == 2);
    CHECK(name(p, g.prefer[0]) == "snooze");
    REQUIRE(g.trace.size() == 2);
    CHECK(name(p, g.trace[1]) == "wellbeing_distribution");
    CHECK(name(p, g.evaluator.function) == "psrb");
    CHECK(name(p, g.explanations) == "reference");
    // One template per outcome of the evaluator, every one given by the reference set.
    REQUIRE(g.templates.size() == p.enums[g.evaluator.shape.outcome_enum].members.size());
    for (const ast::Expr* t : g.templates) CHECK(t != nullptr);

    const check::KnowledgeInfo& k = g.knowledge;
    CHECK(name(p, k.symbol) == "reference_cases");
    CHECK(k.source == "../../../shared/reference/medication/case_base.json");
    CHECK(k.schema.id_column == "case_id");
    CHECK(k.schema.label_column == "acceptability");
    CHECK(k.schema.k == 3);
    CHECK(k.schema.accept_ties);
    CHECK(k.schema.pandas_json_floats);
    CHECK(k.schema.intentions == std::vector<std::string>{"autonomy", "wellbeing"});
    REQUIRE(k.schema.features.size() == k.queries.size());
    REQUIRE(k.schema.partition.has_value());
    CHECK(k.schema.features[*k.schema.partition].name == "action");
    CHECK(k.schema.features[0].kind == kb::Kind::ignored);
    CHECK(k.schema.features[7].name == "no_of_followups");
    CHECK(k.schema.features[7].transform == kb::Transform::yeo_johnson);
    CHECK_FALSE(k.schema.features[7].pinned.has_value());
    CHECK(k.weight != nullptr);
}

TEST_CASE("descriptors: defaults, constants named for properties, pinned parameters, characters") {
    test::TempDir dir("descriptors");
    const auto path = dir.write("p.policy", R"(import std.psrb;
behaviour wait "W" "wait";
behaviour act "A" "act";
traits { care: int in [0, 10]; risk_propensity: number in [-1, 2 * 2]; }
character steady "steady" { risk_propensity: 2.5; care: 7; }
input missed: int;
def care_utility: number = if candidate == act then 1.0 else -0.5;
value care { trait: care; utility: care_utility; }
const strict: bool = true;
const file: string = "cases.csv";
knowledge cases {
  source: file;
  label: "ok"; intention: "why"; k: 5;
  weight: 1.0 / distance;
  accept_ties: not strict;
  feature missed: numeric yeo_johnson(lambda: 0.5, mean: 1, scale: 2) = missed;
}
governor g {
  values: [care];
  positive_threshold: t_positive;
  negative_threshold: t_negative;
  risk: 0.0;
  risk_threshold: risk_threshold(traits.risk_propensity);
  knowledge: cases;
  explanations: plain;
}
)");
    const pipeline::Checked c = pipeline::check(pipeline::root(path.string()));
    const check::CheckedProgram& p = only(c);
    REQUIRE(p.traits.size() == 2);
    CHECK(p.traits[0].integer);
    CHECK(p.traits[1].lo == -1.0);
    CHECK(p.traits[1].hi == 4.0);
    REQUIRE(p.characters.size() == 1);
    CHECK(p.characters[0].traits == std::vector<double>{7.0, 2.5});   // in the traits block's order
    const check::KnowledgeInfo& k = p.governors.at(0).knowledge;
    CHECK(k.source == "cases.csv");
    CHECK(k.schema.id_column == "case_id");   // the default, written once (kb::Schema)
    CHECK(k.schema.label_column == "ok");
    CHECK(k.schema.intention_column == "why");
    CHECK(k.schema.k == 5);
    CHECK_FALSE(k.schema.accept_ties);
    CHECK_FALSE(k.schema.pandas_json_floats);
    CHECK_FALSE(k.schema.partition.has_value());
    REQUIRE(k.schema.features.size() == 1);
    REQUIRE(k.schema.features[0].pinned.has_value());
    CHECK(*k.schema.features[0].pinned == std::array<double, 3>{0.5, 1.0, 2.0});
    CHECK(p.governors[0].prefer.empty());
    CHECK(p.governors[0].trace.empty());
}

TEST_CASE("descriptors: a program with errors has none") {
    test::TempDir dir("descriptors-errors");
    const auto path = dir.write("p.policy", "import std.psrb;\ntraits { care: number in [0, 10]; }\nconst x: int = \"no\";\n");
    const pipeline::Checked c = pipeline::check(pipeline::root(path.string()));
    REQUIRE(c.diags.has_errors());
    REQUIRE(c.programs.size() == 1);
    CHECK(c.programs[0].traits.empty());
    CHECK(c.programs[0].governors.empty());
}

}  // namespace ethos
