// `ethos lint` against plain simulation: what it finds (and what it does not) must hold for the
// characters one samples and runs. The planted faults of tests/lint and their exact texts are
// goldens (tests/run/lint_*.args); here the findings are checked as data, and the reference
// policy's output, which needs ../shared, is checked when that is present.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "engine/analysis/explorer.hpp"
#include "engine/analysis/lint.hpp"
#include "engine/scenario/timeline.hpp"
#include "golden.hpp"
#include "support/loaded_run.hpp"
#include "support/reference.hpp"

namespace ethos::test {
namespace {

// A fixed sequence of characters, the same on every run.
struct Lcg {
    std::uint64_t state = 0x2545F4914F6CDD1Du;
    double uniform(double lo, double hi) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
    }
};

struct Linted {
    std::unique_ptr<LoadedRun> loaded;
    scenario::Interpreter* interpreter = nullptr;
    std::unique_ptr<analysis::Explorer> explorer;
    std::vector<analysis::Exploration> explorations;
    std::vector<analysis::Finding> findings;
    std::vector<analysis::Judgement> judgements;
    analysis::LintOptions options;

    const governor::Program& program() const { return loaded->governor->program(); }

    scenario::Trace run(std::uint32_t scenario, const std::vector<double>& character) {
        return interpreter->run(interpreter->setup_for(scenario, character, "probe"));
    }

    template <typename T>
    std::vector<T> all() const {
        std::vector<T> out;
        for (const analysis::Finding& f : findings)
            if (const T* x = std::get_if<T>(&f)) out.push_back(*x);
        return out;
    }
};

Linted lint(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy, analysis::LintOptions options = {}) {
    Linted l;
    l.options = options;
    l.loaded = load_run(scenario, policy);
    REQUIRE_MESSAGE(l.loaded->governor, l.loaded->problems);
    REQUIRE_MESSAGE(l.loaded->problems.empty(), l.loaded->problems);
    l.interpreter = l.loaded->interpreter;
    l.explorer = std::make_unique<analysis::Explorer>(*l.loaded->run, *l.loaded->governor, *l.interpreter);
    REQUIRE(!l.explorer->shape_error());
    const analysis::Box space = analysis::whole_space(l.program().traits);
    // As `ethos lint` does: every scenario explored, every cell logged, then linted.
    analysis::LintRun linted = analysis::lint_program(*l.explorer, *l.loaded->run, l.program(),
                                                      l.loaded->governor->governor().case_base(), space, options);
    REQUIRE_MESSAGE(!linted.failed, (linted.failed ? linted.failed->second.message : std::string()));
    CHECK(linted.explorations.size() == l.loaded->run->scenarios.size());
    l.explorations = std::move(linted.explorations);
    l.findings = std::move(linted.findings);
    l.judgements = std::move(linted.judgements);
    REQUIRE(l.judgements.size() == l.findings.size());
    return l;
}

std::vector<std::vector<double>> random_characters(const governor::Program& p, int n) {
    Lcg lcg;
    std::vector<std::vector<double>> out;
    for (int i = 0; i < n; ++i) {
        std::vector<double> c;
        for (const graph::TraitDesc& t : p.traits) c.push_back(lcg.uniform(t.lo, t.hi));
        out.push_back(c);
    }
    return out;
}

std::filesystem::path lint_dir() { return source_dir() / "tests" / "lint"; }

// Each L005 finding, replayed: the character's own run and the run across the breakpoint, within
// the margin, show the two timelines it names.
void confirm_breakpoints(Linted& l) {
    for (const analysis::NearBreakpoint& f : l.all<analysis::NearBreakpoint>()) {
        const governor::CharacterDesc& ch = l.program().characters[f.character];
        CAPTURE(ch.name);
        CAPTURE(l.program().traits[f.trait].name);
        std::vector<double> across = ch.traits;
        across[f.trait] = f.above ? analysis::next_up(f.breakpoint, false) : f.breakpoint;
        CHECK(std::abs(across[f.trait] - ch.traits[f.trait]) <= l.options.margin);
        const auto here = scenario::timeline_of(l.run(f.scenario, ch.traits), l.program());
        const auto there = scenario::timeline_of(l.run(f.scenario, across), l.program());
        CHECK(catalogue::timeline_text(here) == catalogue::timeline_text(f.here));
        CHECK(catalogue::timeline_text(there) == catalogue::timeline_text(f.there));
        CHECK(here != there);
    }
}

}  // namespace

TEST_CASE("lint: the ward policy plants nothing, and lint finds nothing") {
    Linted l = lint(lint_dir() / "ward.scenario", std::nullopt);
    CHECK(l.findings.empty());
}

TEST_CASE("lint: the rules it says never fire are broken in no sampled run, and the others are") {
    Linted l = lint(lint_dir() / "ward.scenario", lint_dir() / "unreachable_rules.policy");
    std::set<std::int64_t> never;
    for (const analysis::RuleNeverFires& f : l.all<analysis::RuleNeverFires>()) never.insert(l.program().rules[f.rule].id);
    CHECK(never == std::set<std::int64_t>{3, 4});
    CHECK(l.findings.size() == 2);
    std::set<std::int64_t> broken;
    for (const auto& c : random_characters(l.program(), 60))
        for (const scenario::DecisionRecord& d : l.run(0, c).decisions)
            for (const governor::CandidateReport& r : d.decision.candidates) broken.insert(r.rules_broken.begin(), r.rules_broken.end());
    CHECK(broken == std::set<std::int64_t>{1, 2});
}

// Issue 18: allows in the policy and on the command line, and --deny over both.
TEST_CASE("lint: an allow accepts its finding, --deny overrides it, and an allow of nothing is stale") {
    Linted l = lint(lint_dir() / "ward.scenario", lint_dir() / "allowed.policy");
    REQUIRE(l.findings.size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
        CHECK(l.judgements[i].verdict == analysis::Verdict::allowed);
        REQUIRE(l.judgements[i].allow);
        CHECK(l.program().allows[*l.judgements[i].allow].name == std::to_string(l.program().rules[std::get<analysis::RuleNeverFires>(l.findings[i]).rule].id));
    }
    analysis::LintOptions deny;
    deny.deny = {"L001"};
    for (const analysis::Judgement& j : analysis::judge(l.program(), l.findings, deny)) {
        CHECK(j.verdict == analysis::Verdict::denied);
        CHECK(j.allow.has_value());
    }
    Linted stale = lint(lint_dir() / "ward.scenario", lint_dir() / "stale_allow.policy");
    REQUIRE(stale.all<analysis::StaleAllow>().size() == 2);   // without --kb hole.csv, no L003 either
    CHECK(stale.all<analysis::AllowWithoutReason>().empty());
    analysis::LintOptions allow;
    allow.allow = {"L007"};
    for (const analysis::Judgement& j : analysis::judge(stale.program(), stale.findings, allow)) {
        CHECK(j.verdict == analysis::Verdict::allowed);
        CHECK(!j.allow.has_value());
    }
}

TEST_CASE("lint: the behaviour it says is never recommended is recommended for no sampled character") {
    Linted l = lint(lint_dir() / "ward.scenario", lint_dir() / "never_recommended.policy");
    const auto found = l.all<analysis::NeverRecommended>();
    REQUIRE(found.size() == 1);
    CHECK(l.findings.size() == 1);
    const std::uint32_t call = *l.program().behaviour("call");
    CHECK(found[0].behaviour == call);
    CHECK(found[0].proposed == 4);
    for (const auto& c : random_characters(l.program(), 60))
        for (const scenario::DecisionRecord& d : l.run(0, c).decisions)
            for (std::uint32_t i : d.decision.recommended) CHECK(d.decision.candidates[i].behaviour != call);
}

TEST_CASE("lint: characters on and near a breakpoint, confirmed by running both sides") {
    Linted l = lint(lint_dir() / "ward.scenario", lint_dir() / "on_breakpoint.policy");
    const auto found = l.all<analysis::NearBreakpoint>();
    REQUIRE(found.size() == 2);
    CHECK(l.findings.size() == 2);
    CHECK(l.program().characters[found[0].character].name == "exact");
    CHECK(found[0].above);
    CHECK(found[0].breakpoint == 5);
    CHECK(l.program().characters[found[1].character].name == "close");
    CHECK(!found[1].above);
    CHECK(found[1].breakpoint == 5);
    confirm_breakpoints(l);
}

TEST_CASE("lint: no paper character sits within the default margin of a breakpoint, and within 1, each finding replays") {
    const auto scenarios = source_dir() / "scenarios" / "table1.scenario";
    Linted near = lint(scenarios, std::nullopt);
    CHECK(near.all<analysis::NearBreakpoint>().empty());
    // Sampled: moving any trait of any character by up to the margin keeps every timeline.
    for (std::uint32_t s = 0; s < near.loaded->run->scenarios.size(); ++s)
        for (const governor::CharacterDesc& ch : near.program().characters) {
            const auto home = catalogue::timeline_text(scenario::timeline_of(near.run(s, ch.traits), near.program()));
            for (std::size_t t = 0; t < ch.traits.size(); ++t)
                for (double dx : {-0.05, -0.02, 0.02, 0.05}) {
                    std::vector<double> p = ch.traits;
                    p[t] = std::clamp(p[t] + dx, near.program().traits[t].lo, near.program().traits[t].hi);
                    CHECK(catalogue::timeline_text(scenario::timeline_of(near.run(s, p), near.program())) == home);
                }
        }
    analysis::LintOptions wide_options;
    wide_options.distance = 100;
    wide_options.margin = 1;
    Linted wide = lint(scenarios, std::nullopt, wide_options);
    CHECK(wide.all<analysis::NearBreakpoint>().size() == 3);
    confirm_breakpoints(wide);
}

TEST_CASE("lint: the facility's case base has no contradictions, and its holes are queries far from every case") {
    Linted l = lint(source_dir() / "scenarios" / "table1.scenario", std::nullopt);
    CHECK(l.all<analysis::ContradictoryCases>().empty());
    const auto holes = l.all<analysis::CoverageHole>();
    CHECK(holes.size() == 22);
    for (const analysis::CoverageHole& h : holes) {
        REQUIRE(h.distance);
        CHECK(*h.distance > l.options.distance);
    }
}

TEST_CASE("lint: with the reference policy and its case base, only the misspelt rule 2") {
    if (!need_medication_reference()) return;
    const Run run = run_ethos(lint_dir(), "lint ../../scenarios/table1.scenario --policy ../reference/reference.policy --kb '" +
                                              medication_case_base().string() + "'");
    CHECK(run.output ==
          "../reference/reference.policy:30:1: warning[L001]: rule 2 never fires: its condition holds at no decision of the "
          "scenarios `case1`, `case2`, `case3`, `case4`, `case5`, `case6`, for any character\n"
          "1 warning\n");
    CHECK(run.exit_code == 1);
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("lint: the case values it says no query has are in no query of a sampled run, and in the cases it names") {
    Linted l = lint(lint_dir() / "quiet.scenario", std::nullopt);
    const auto unqueried = l.all<analysis::UnqueriedValue>();
    REQUIRE(unqueried.size() == 2);   // action `call` (the partition) and asked `true`
    const kb::CaseBase& base = *l.loaded->governor->governor().case_base();
    std::set<std::pair<std::size_t, std::string>> queried;
    for (const auto& character : random_characters(l.program(), 40))
        for (const scenario::DecisionRecord& d : l.run(0, character).decisions)
            for (const governor::CandidateReport& c : d.decision.candidates)
                for (std::size_t f = 0; f < c.query.size(); ++f)
                    if (c.query[f].tag == kb::Value::Tag::text) queried.emplace(f, c.query[f].text);
    CHECK(queried.contains({2, "wait"}));   // the sample does query: a value it has is not reported
    for (const analysis::UnqueriedValue& u : unqueried) {
        CAPTURE(base.schema.features[u.feature].name);
        CHECK(!queried.contains({u.feature, u.value.text}));
        REQUIRE(!u.cases.empty());
        for (std::size_t i = 0; i < base.cases.size(); ++i) {
            const bool has = base.cases[i].features[u.feature].text == u.value.text;
            CHECK(has == (std::find(u.cases.begin(), u.cases.end(), i) != u.cases.end()));
        }
    }
    // The ward's own rounds query every value its cases have.
    CHECK(lint(lint_dir() / "ward.scenario", std::nullopt).all<analysis::UnqueriedValue>().empty());
}

}  // namespace ethos::test
