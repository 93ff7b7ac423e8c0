// `ethos lint`: what a policy never does in its scenarios, for any character, where its case base
// is thin or contradicts itself, and which of its characters sit a hair from another behaviour.
// Exact, like tuning: it reads the explorer's leaves (every character's run) and the decisions
// of every cell the explorer rated, never a sample. Each finding keeps what it is about; the
// renderer (render/lint.hpp) places it and words it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "engine/analysis/explorer.hpp"
#include "engine/knowledge/case_base.hpp"

namespace ethos::analysis {

struct LintOptions {
    // L003: the retriever's distance (sum of the per-feature terms) beyond which a query has no
    // case near it. 0.5 is half of one whole feature apart: a min-max feature across half its
    // range, a standardised one half a standard deviation off, or a categorical value whose
    // labels split a quarter differently.
    double distance = 0.5;
    // L005: how close to a breakpoint, in trait units, a character sits a hair from it.
    double margin = 0.05;
    // `--allow CODE` and `--deny CODE`: every finding of these codes is allowed, or an error even
    // where the policy allows it. Known codes (shape::lint_codes); deny wins over allow.
    std::vector<std::string> allow, deny;
};

// A decision point: the step of a scenario's runs.
struct Site {
    std::uint32_t scenario = 0;
    std::int64_t step = 0;
    friend auto operator<=>(const Site&, const Site&) = default;
};

// L001: no candidate breaks the rule at any decision of any run.
struct RuleNeverFires {
    std::uint32_t rule = 0;                  // index into governor::Program::rules
    std::size_t holds = 0;                   // decision points where its condition held for a candidate
    std::optional<Site> first_hold;
};

// L002: proposed, but at every decision some other candidate was more desirable, for every character.
struct NeverRecommended {
    std::uint32_t behaviour = 0;
    std::size_t proposed = 0;                // decision points where it was a candidate
    Site first;
};

// L003: a query with no case within LintOptions::distance.
struct CoverageHole {
    Site at;
    std::uint32_t candidate = 0;             // behaviour
    std::optional<double> distance;          // to the nearest case; none: no case is eligible
    std::optional<std::size_t> nearest;      // index into CaseBase::cases
};

// L004: `second` has the same features as the earlier `first` and the opposite label.
struct ContradictoryCases {
    std::size_t first = 0, second = 0;       // indices into CaseBase::cases
};

// L005: moving one trait of a character by at most the margin changes a scenario's timeline.
struct NearBreakpoint {
    std::uint32_t character = 0;
    std::uint32_t scenario = 0;
    std::uint32_t trait = 0;
    double breakpoint = 0;                   // the last value on the low side
    std::int32_t why = no_reason;            // the constraint behind it
    bool above = false;                      // the other behaviour lies above the character's value
    std::vector<catalogue::TimelineEntry> here, there;   // the character's timeline, and across
};

// L008: a categorical feature's value that cases have and no query of the scenarios has, for any
// character: the feature counts against those cases at every decision (and a partition's never
// lets them be compared). Valid, since the query's type can give it (a value outside that type is
// an error when the case base loads); but these cases are not what the scenarios exercise.
struct UnqueriedValue {
    std::size_t feature = 0;                 // index into Schema::features
    kb::Value value;
    std::vector<std::size_t> cases;          // indices into CaseBase::cases, in file order
};

// L006: an `allow` without a reason, or with an empty one.
struct AllowWithoutReason {
    std::uint32_t allow = 0;                 // index into governor::Program::allows
};

// L007: an `allow` that matches no finding (stale once the policy or its cases changed).
struct StaleAllow {
    std::uint32_t allow = 0;
};

using Finding = std::variant<RuleNeverFires, NeverRecommended, CoverageHole, ContradictoryCases, NearBreakpoint,
                             AllowWithoutReason, StaleAllow, UnqueriedValue>;

// The finding's code, L001…
std::string_view code_of(const Finding& f);

// What becomes of a finding: a warning, accepted (by an `allow` of the policy or `--allow`), or an
// error (`--deny`, which overrides both).
enum class Verdict { warning, allowed, denied };

struct Judgement {
    Verdict verdict = Verdict::warning;
    std::optional<std::uint32_t> allow;      // the policy's allow that matches it (governor::Program::allows)
};

// Which behaviours the cells of the explorations proposed and recommended: feed it every cell
// (Explorer::explore's CellObserver) before linting.
struct RecommendationLog {
    explicit RecommendationLog(std::size_t behaviours);
    void record(std::uint32_t scenario, const scenario::DecisionRecord& at, const governor::Decision& cell);

    std::vector<std::vector<Site>> proposed;      // per behaviour, sorted, distinct
    std::vector<bool> recommended;                // per behaviour
};

struct LintInput {
    const scenario::RunProgram& run;                 // its scenarios
    const governor::Program& program;
    const kb::CaseBase* cases = nullptr;          // null: no case base loaded
    const std::vector<Exploration>& explorations; // one per scenario explored, over `space`
    const RecommendationLog& log;
    const Box& space;                             // the characters explored
};

// Every finding, by code, each code in a fixed order (rule, behaviour, scenario and step, case
// file line, character).
// Then one L006 per allow without a reason, and one L007 per allow that matches none of them.
std::vector<Finding> lint(const LintInput& in, const LintOptions& options);

// Each finding's verdict, in order.
std::vector<Judgement> judge(const governor::Program& program, const std::vector<Finding>& findings, const LintOptions& options);

// What `ethos lint` computes: every scenario of `run` explored over `space` (each rated cell
// logged), then linted. When a scenario cannot be explored, `failed` names it with the explorer's
// error, and nothing is linted.
struct LintRun {
    std::vector<Exploration> explorations;       // one per scenario, in order
    RecommendationLog log;
    std::vector<Finding> findings;
    std::vector<Judgement> judgements;           // aligned with findings
    std::optional<std::pair<std::uint32_t, Error>> failed;
};

LintRun lint_program(Explorer& explorer, const scenario::RunProgram& run, const governor::Program& program,
                     const kb::CaseBase* cases, const Box& space, const LintOptions& options);

}  // namespace ethos::analysis
