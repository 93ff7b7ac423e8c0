#include "render/lint.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grammar/code_log.hpp"
#include "render/region_text.hpp"

namespace ethos::render {

using nlohmann::ordered_json;

namespace {

struct Placed {
    std::string file;
    std::uint32_t line = 0;
    std::uint32_t column = 0;                 // 0: a case-file row, which has no column
    std::string code;
    std::string message;
    ordered_json data;
    analysis::Judgement judgement{};
};

std::string plural(std::size_t n, const char* one, const char* many) { return fmt::format("{} {}", n, n == 1 ? one : many); }

Placed at(const LintView& v, Range r, const char* code) {
    const LineCol lc = v.sources.file(r.file).line_col(r.begin);
    return {v.sources.file(r.file).path(), lc.line, lc.column, code, {}, ordered_json::object()};
}

std::string scenarios_text(const scenario::RunProgram& run) {
    std::vector<std::string> names;
    for (const scenario::ScenarioDesc& s : run.scenarios) names.push_back(fmt::format("`{}`", s.name));
    return names.size() == 1 ? "scenario " + names[0] : fmt::format("scenarios {}", fmt::join(names, ", "));
}

std::string site_text(const analysis::Site& s, const scenario::RunProgram& run) {
    return fmt::format("step {} of `{}`", s.step, run.scenarios[s.scenario].name);
}

Placed rule_finding(const LintView& v, const analysis::RuleNeverFires& f) {
    const governor::RuleDesc& rule = v.program.rules[f.rule];
    Placed p = at(v, rule.range, "L001");
    if (!f.first_hold)
        p.message = fmt::format("rule {} never fires: its condition holds at no decision of the {}, for any character", rule.id,
                                scenarios_text(v.run));
    else
        p.message = fmt::format("rule {} never fires: its condition holds at {} of the {} (first at {}), but only candidates that "
                                "comply with it are proposed there, for any character",
                                rule.id, plural(f.holds, "decision point", "decision points"), scenarios_text(v.run),
                                site_text(*f.first_hold, v.run));
    p.data = {{"rule", rule.id}, {"condition_holds", f.holds}};
    return p;
}

Placed behaviour_finding(const LintView& v, const analysis::NeverRecommended& f) {
    Placed p = at(v, v.program.behaviour_ranges[f.behaviour], "L002");
    p.message = fmt::format("behaviour `{}` is never recommended: it is a candidate at {} of the {} (first at {}), and at every one "
                            "another candidate is more desirable, for every character",
                            v.program.behaviours[f.behaviour], plural(f.proposed, "decision point", "decision points"),
                            scenarios_text(v.run), site_text(f.first, v.run));
    p.data = {{"behaviour", v.program.behaviours[f.behaviour]}, {"proposed", f.proposed}};
    return p;
}

Placed hole_finding(const LintView& v, const analysis::CoverageHole& f) {
    Placed p = at(v, v.program.knowledge.range, "L003");
    const std::string query = fmt::format("the query for `{}` at {}", v.program.behaviours[f.candidate], site_text(f.at, v.run));
    p.data = {{"scenario", v.run.scenarios[f.at.scenario].name}, {"step", f.at.step}, {"candidate", v.program.behaviours[f.candidate]},
              {"limit", v.options.distance}};
    if (!f.distance) {
        const auto& schema = v.cases->schema;
        const std::string partition =
            schema.partition ? fmt::format(" the query's `{}` and", schema.features[*schema.partition].name) : std::string();
        p.message = fmt::format("knowledge `{}` has no case eligible for {}: none has{} a value for every feature the query has",
                                v.program.knowledge.name, query, partition);
        p.data["distance"] = nullptr;
        p.data["nearest_case"] = nullptr;
        return p;
    }
    const kb::Case& nearest = v.cases->cases[*f.nearest];
    p.message = fmt::format("knowledge `{}` has no case within {} of {}: the nearest, case {} ({}:{}), is at distance {}",
                            v.program.knowledge.name, number_text(v.options.distance), query, nearest.id, v.cases->path, nearest.line,
                            number_text(*f.distance));
    p.data["distance"] = *f.distance;
    p.data["nearest_case"] = nearest.id;
    return p;
}

Placed cases_finding(const LintView& v, const analysis::ContradictoryCases& f) {
    const kb::Case& first = v.cases->cases[f.first];
    const kb::Case& second = v.cases->cases[f.second];
    Placed p{v.cases->path, second.line, 0, "L004", {}, ordered_json::object()};
    p.message = fmt::format("case {} contradicts case {} (line {}): the same value in every feature the distance compares, but "
                            "label {} against {}",
                            second.id, first.id, first.line, second.label, first.label);
    p.data = {{"case", second.id}, {"label", second.label}, {"first_case", first.id}, {"first_line", first.line}, {"first_label", first.label}};
    return p;
}

Placed unqueried_finding(const LintView& v, const analysis::UnqueriedValue& f) {
    const auto& schema = v.cases->schema;
    const kb::Case& first = v.cases->cases[f.cases.front()];
    Placed p{v.cases->path, first.line, 0, "L008", {}, ordered_json::object()};
    const std::string& feature = schema.features[f.feature].name;
    const bool text = f.value.tag == kb::Value::Tag::text;
    const std::string value = text ? f.value.text : number_text(f.value.number);
    std::vector<std::int64_t> ids;
    for (std::size_t i : f.cases) ids.push_back(v.cases->cases[i].id);
    std::string others;
    if (ids.size() > 1) {
        const std::size_t shown = std::min<std::size_t>(ids.size() - 1, 5);
        others = fmt::format(", and {} more ({}{})", ids.size() - 1,
                             fmt::join(ids.begin() + 1, ids.begin() + 1 + static_cast<std::ptrdiff_t>(shown), ", "),
                             ids.size() - 1 > shown ? ", …" : "");
    }
    const char* them = ids.size() == 1 ? "it" : "them";
    const bool partition = schema.partition && *schema.partition == f.feature;
    const std::string effect =
        partition ? fmt::format("compares only cases of the query's `{}`, so it never retrieves {}", feature, them)
                  : fmt::format("counts the feature against {} at every decision", them);
    p.message = fmt::format("no query of the {} has `{}` for `{}`, for any character, but case {} does{}: knowledge `{}` {}",
                            scenarios_text(v.run), value, feature, ids.front(), others, v.program.knowledge.name, effect);
    p.data = {{"feature", feature}, {"cases", ids}, {"partition", partition}};
    p.data["value"] = text ? ordered_json(f.value.text) : ordered_json(f.value.number);
    return p;
}

// `behaviour 7` when the catalogue names the timeline, else the timeline itself; both timelines
// when the catalogue gives them one name.
std::pair<std::string, std::string> behaviours_text(const LintView& v, const analysis::NearBreakpoint& f) {
    std::optional<std::int64_t> here, there;
    if (v.catalogue) {
        here = catalogue::match_catalogue(*v.catalogue, f.here);
        there = catalogue::match_catalogue(*v.catalogue, f.there);
    }
    if (here && there && *here == *there) here = there = std::nullopt;
    auto name = [](const std::optional<std::int64_t>& id, const std::vector<catalogue::TimelineEntry>& timeline) {
        return id ? fmt::format("behaviour {}", *id) : fmt::format("timeline `{}`", catalogue::timeline_text(timeline));
    };
    return {name(here, f.here), name(there, f.there)};
}

Placed breakpoint_finding(const LintView& v, const analysis::NearBreakpoint& f) {
    const governor::CharacterDesc& ch = v.program.characters[f.character];
    const graph::TraitDesc& trait = v.program.traits[f.trait];
    Placed p = at(v, ch.range, "L005");
    const double x = ch.traits[f.trait];
    const double other = f.above ? analysis::next_up(f.breakpoint, trait.integer) : f.breakpoint;
    const bool on = other == (f.above ? analysis::next_up(x, trait.integer) : analysis::next_down(x, trait.integer));
    // The other side: above the breakpoint, or at it and below.
    // Shown as tune shows bounds (at most 6 significant digits, rounded inside); exact in the data.
    const std::string across = f.above ? readable_bound_text({other, f.why}, false, f.trait, v.program.traits)
                                       : readable_bound_text({f.breakpoint, f.why}, true, f.trait, v.program.traits);
    const auto [here, there] = behaviours_text(v, f);
    const std::string& scenario = v.run.scenarios[f.scenario].name;
    p.message = fmt::format("character `{}` sits {} a breakpoint of `{}`: {} {} gives {}, {} gives {}", ch.name,
                            on ? "on" : fmt::format("within {} of", number_text(v.options.margin)), scenario, trait.name,
                            number_text(x), here, across, there);
    if (f.why != analysis::no_reason)
        p.message += "; " + bound_reason(v.constraints[static_cast<std::size_t>(f.why)], f.above, v.run, v.program) +
                     fmt::format(" at {} {}", trait.name, number_text(x));
    p.data = {{"character", ch.name}, {"scenario", scenario}, {"trait", trait.name}, {"value", x}, {"breakpoint", f.breakpoint},
              {"side", f.above ? "above" : "below"}, {"on", on}, {"behaviour", here}, {"across", there},
              {"timeline", catalogue::timeline_text(f.here)}, {"across_timeline", catalogue::timeline_text(f.there)}};
    return p;
}

// An allow as written: `allow L001 rule 2`.
std::string allow_text(const shape::AllowInfo& a) {
    return fmt::format("allow {} {} {}", a.code, shape::subject_word(a.subject), a.name);
}

Placed allow_finding(const LintView& v, const analysis::AllowWithoutReason& f) {
    const shape::AllowInfo& a = v.program.allows[f.allow];
    Placed p = at(v, a.range, "L006");
    p.message = fmt::format("`{}` gives no reason: say why the finding is accepted, for whoever reviews the policy next", allow_text(a));
    p.data = {{"allow", allow_text(a)}};
    return p;
}

Placed stale_finding(const LintView& v, const analysis::StaleAllow& f) {
    const shape::AllowInfo& a = v.program.allows[f.allow];
    Placed p = at(v, a.range, "L007");
    p.message = fmt::format("`{}` allows nothing: lint finds no {} on {} {} in the {}; remove it", allow_text(a), a.code,
                            shape::subject_word(a.subject), a.subject == shape::LintSubject::rule ? a.name : "`" + a.name + "`",
                            scenarios_text(v.run));
    p.data = {{"allow", allow_text(a)}};
    return p;
}

std::vector<Placed> placed(const LintView& v) {
    std::vector<Placed> out;
    for (std::size_t i = 0; i < v.findings.size(); ++i) {
        const analysis::Finding& f = v.findings[i];
        out.push_back(std::visit(
            [&](const auto& x) {
                using T = std::decay_t<decltype(x)>;
                if constexpr (std::is_same_v<T, analysis::RuleNeverFires>) return rule_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::NeverRecommended>) return behaviour_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::CoverageHole>) return hole_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::ContradictoryCases>) return cases_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::NearBreakpoint>) return breakpoint_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::AllowWithoutReason>) return allow_finding(v, x);
                else if constexpr (std::is_same_v<T, analysis::UnqueriedValue>) return unqueried_finding(v, x);
                else return stale_finding(v, x);
            },
            f));
        out.back().judgement = v.judgements[i];
        log_emitted_code(out.back().code);
    }
    // Stable: findings at one place keep the engine's order (scenario, step, candidate).
    std::stable_sort(out.begin(), out.end(), [](const Placed& a, const Placed& b) {
        return std::tie(a.file, a.line, a.column, a.code) < std::tie(b.file, b.line, b.column, b.code);
    });
    return out;
}

}  // namespace

std::string lint_text(const LintView& v) {
    std::string out;
    std::size_t errors = 0, warnings = 0, allowed = 0;
    for (const Placed& p : placed(v)) {
        if (p.judgement.verdict == analysis::Verdict::allowed) {
            ++allowed;
            continue;
        }
        const bool error = p.judgement.verdict == analysis::Verdict::denied;
        ++(error ? errors : warnings);
        const std::string where = p.column ? fmt::format("{}:{}:{}", p.file, p.line, p.column) : fmt::format("{}:{}", p.file, p.line);
        out += fmt::format("{}: {}[{}]: {}\n", where, error ? "error" : "warning", p.code, p.message);
    }
    if (errors + warnings + allowed == 0) return out;
    std::vector<std::string> counts;
    if (errors) counts.push_back(plural(errors, "error", "errors"));
    if (warnings || !errors) counts.push_back(plural(warnings, "warning", "warnings"));
    if (allowed) counts.push_back(fmt::format("{} allowed", allowed));
    return out + fmt::format("{}\n", fmt::join(counts, ", "));
}

ordered_json lint_json(const LintView& v) {
    ordered_json findings = ordered_json::array();
    for (const Placed& p : placed(v)) {
        ordered_json j;
        j["code"] = p.code;
        j["file"] = p.file;
        j["line"] = p.line;
        j["column"] = p.column ? ordered_json(p.column) : ordered_json(nullptr);
        j["message"] = p.message;
        j["level"] = p.judgement.verdict == analysis::Verdict::denied    ? "error"
                     : p.judgement.verdict == analysis::Verdict::allowed ? "allowed"
                                                                          : "warning";
        j["allowed"] = p.judgement.verdict == analysis::Verdict::allowed;
        // The policy's reason, even when `--deny` overrides its allow; null without one.
        const auto& reason = p.judgement.allow ? v.program.allows[*p.judgement.allow].reason : std::nullopt;
        j["reason"] = reason ? ordered_json(*reason) : ordered_json(nullptr);
        j["data"] = p.data;
        findings.push_back(j);
    }
    ordered_json out;
    out["schema"] = "ethos-lint/1";
    out["distance"] = v.options.distance;
    out["margin"] = v.options.margin;
    out["findings"] = findings;
    return out;
}

}  // namespace ethos::render
