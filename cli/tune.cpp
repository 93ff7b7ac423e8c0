// `ethos tune [FILE] --want SCENARIO=ID …`: the exact region of character space whose runs show
// every wanted behaviour, or why no character can. Exit 0 with a region, 1 without.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <variant>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/analysis.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/analysis/tune.hpp"
#include "ethos/project.hpp"
#include "render/tuning.hpp"

namespace ethos::cli {

namespace {

std::optional<std::int64_t> integer(const std::string& s) {
    std::int64_t x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
    return x;
}

// `SCENARIO=TIMELINE`: a timeline pattern in the catalogue's format, its codes the policy's.
std::optional<analysis::Want> timeline_want(const Analysis& a, analysis::Want w, const std::string& text, const std::string& flag) {
    auto parsed = catalogue::parse_pattern(text);
    if (const auto* e = std::get_if<catalogue::PatternError>(&parsed)) {
        report_error(a.common, code::bad_value, flag, fmt::format("expected a behaviour id or a timeline such as `2 REM; 3 SNZ ...` after `=`: at column {} of the "
                           "timeline, {}", e->at.begin + 1, e->message));
        return std::nullopt;
    }
    catalogue::TimelinePattern pattern = std::get<catalogue::ParsedPattern>(std::move(parsed)).pattern;
    const auto& codes = a.program().short_codes;
    auto known = [&](const std::string& code) { return std::find(codes.begin(), codes.end(), code) != codes.end(); };
    for (const auto& entry : pattern.entries) {
        std::vector<std::string> used{entry.code};
        if (entry.candidates)
            for (const auto& [code, d] : *entry.candidates) used.push_back(code);
        for (const std::string& code : used)
            if (!known(code)) {
                report_error(a.common, code::no_such, flag, fmt::format("the policy has no behaviour with the code `{}`; the codes are {}", code, fmt::join(codes, ", ")));
                return std::nullopt;
            }
    }
    w.pattern = std::move(pattern);
    return w;
}

// `SCENARIO=ID` (a catalogue id), `SCENARIO=TIMELINE` or `SCENARIO@STEP=BEHAVIOUR` (its name or
// short code).
std::optional<analysis::Want> parse_want(const Analysis& a, const std::string& text) {
    const std::string flag = "--want " + text;
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
        report_error(a.common, code::bad_value, flag, "expected SCENARIO=ID, SCENARIO=TIMELINE or SCENARIO@STEP=BEHAVIOUR");
        return std::nullopt;
    }
    std::string name = text.substr(0, eq);
    const std::string what = text.substr(eq + 1);
    analysis::Want w;
    w.text = text;
    const auto at = name.find('@');
    std::optional<std::int64_t> step;
    if (at != std::string::npos) {
        step = integer(name.substr(at + 1));
        if (!step || *step < 1) {
            report_error(a.common, code::bad_value, flag, fmt::format("expected a step number from 1 after `@`, found `{}`", name.substr(at + 1)));
            return std::nullopt;
        }
        name = name.substr(0, at);
    }
    auto scenario = scenario_named(a, name, flag);
    if (!scenario) return std::nullopt;
    w.scenario = *scenario;
    const governor::Program& p = a.program();
    if (step) {
        w.step = *step;
        for (std::uint32_t b = 0; b < p.behaviours.size(); ++b)
            if (p.behaviours[b] == what || p.short_codes[b] == what) {
                w.action = b;
                return w;
            }
        report_error(a.common, code::no_such, flag, fmt::format("the policy has no behaviour `{}`; it has {}", what, fmt::join(p.behaviours, ", ")));
        return std::nullopt;
    }
    const auto id = integer(what);
    if (!id) return timeline_want(a, std::move(w), what, flag);
    if (!a.catalogue) {
        report_error(a.common, code::nothing, flag, "the program declares no catalogue of behaviours (or several: choose one with --catalogue)");
        return std::nullopt;
    }
    std::vector<std::int64_t> ids;
    for (const catalogue::CatalogueEntry& e : a.catalogue->info.entries) {
        if (e.id == *id) {
            w.behaviour = *id;
            return w;
        }
        ids.push_back(e.id);
    }
    report_error(a.common, code::no_such, flag, fmt::format("catalogue `{}` has no behaviour {}; it has {}", a.catalogue->name, *id, fmt::join(ids, ", ")));
    return std::nullopt;
}

// A word as a shell reads it back: as it is when it holds nothing the shell treats specially, else
// in single quotes.
std::string shell_word(const std::string& s) {
    constexpr std::string_view plain = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./-=:,+@%";
    if (!s.empty() && s.find_first_not_of(plain) == std::string::npos) return s;
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// A file as `ethos run` finds it again: as typed, or, when it came from a project (the one worked
// in, or the shipped data), from that project's root, which `ethos run` searches; never a path of
// this machine, so that the command reads the same wherever the project lies.
std::string runnable(const std::string& file) {
    const std::filesystem::path p(file);
    if (!p.is_absolute()) return file;
    if (auto manifest = Project::locate(p.parent_path())) {
        const std::filesystem::path rel = p.lexically_normal().lexically_relative(manifest->parent_path().lexically_normal());
        if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
    }
    return file;
}

// `ethos run` of the same program: the file analysed, with the policy and case base it was given.
std::string rerun(const AnalysisFlags& f) {
    std::string out = "ethos run " + shell_word(runnable(f.file));
    if (!f.policy.empty()) out += " --policy " + shell_word(f.policy);
    if (!f.kb.empty()) out += " --kb " + shell_word(f.kb);
    return out;
}

}  // namespace

int run_tune(const Common& common, const TuneOptions& o) {
    int exit = ok;
    auto a = open_analysis(common, o.analysis, exit);
    if (!a) return exit;
    if (o.wants.empty()) {
        report_error(common, code::usage, "ethos tune", "give at least one --want SCENARIO=ID");
        return bad_input;
    }
    std::vector<analysis::Want> wants;
    for (const std::string& text : o.wants) {
        auto w = parse_want(*a, text);
        if (!w) return bad_input;
        wants.push_back(std::move(*w));
    }
    std::vector<const analysis::Exploration*> explorations;
    for (const analysis::Want& w : wants) {
        const analysis::Exploration* ex = a->exploration(w.scenario);
        if (!ex) return bad_input;
        explorations.push_back(ex);
    }
    const analysis::TuneAnswer answer = analysis::tune(explorations, wants, a->catalogue ? &a->catalogue->info : nullptr, a->program().traits,
                                                       *a->explorer);
    const render::TuningView view{answer, wants, a->explorer->constraints(), a->session->run, a->program(),
                                  a->catalogue ? &a->catalogue->info : nullptr, rerun(o.analysis)};
    if (o.format == "json")
        fmt::print("{}\n", render::tuning_json(view).dump(2));
    else
        fmt::print("{}", render::tuning_text(view));
    return answer.region.empty() ? failed : ok;
}

}  // namespace ethos::cli
