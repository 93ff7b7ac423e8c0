// `ethos lint [FILE]`: explores every scenario of the program over all characters and reports
// what the policy never does, the holes and contradictions of its case base, and the characters
// a hair from another behaviour. Exit 0 when every finding is allowed (or there is none), 1 otherwise.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/analysis.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/analysis/lint.hpp"
#include "engine/shape/lint_codes.hpp"
#include "grammar/suggest.hpp"
#include "render/lint.hpp"

namespace ethos::cli {

namespace {

// A finite number ≥ 0 for `flag`, or the default when the flag was not given.
bool non_negative(const Common& common, const std::string& flag, const std::string& text, double& out) {
    if (text.empty()) return true;
    double x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(x) || x < 0) {
        report_error(common, code::bad_value, fmt::format("{} {}", flag, text), fmt::format("expected a number from 0, found `{}`", text));
        return false;
    }
    out = x;
    return true;
}

// `--allow CODE` / `--deny CODE`: each a code of lint's.
bool known_codes(const Common& common, const std::string& flag, const std::vector<std::string>& given, std::vector<std::string>& out) {
    std::vector<std::string> codes;
    for (const shape::LintCode& c : shape::lint_codes) codes.emplace_back(c.code);
    for (const std::string& code : given) {
        if (std::find(codes.begin(), codes.end(), code) == codes.end()) {
            const std::string hint = did_you_mean(code, codes);
            report_error(common, code::no_such, fmt::format("{} {}", flag, code),
                         fmt::format("`{}` is not the code of a lint finding; {}", code,
                                     hint.empty() ? fmt::format("the codes are {}", fmt::join(codes, ", ")) : hint));
            return false;
        }
        out.push_back(code);
    }
    return true;
}

}  // namespace

int run_lint(const Common& common, const LintOptions& o) {
    analysis::LintOptions options;
    if (!non_negative(common, "--distance", o.distance, options.distance) || !non_negative(common, "--margin", o.margin, options.margin) ||
        !known_codes(common, "--allow", o.allow, options.allow) || !known_codes(common, "--deny", o.deny, options.deny))
        return bad_input;
    int exit = ok;
    auto a = open_analysis(common, o.analysis, exit);
    if (!a) return exit;
    const scenario::RunProgram& run = a->session->run;
    const kb::CaseBase* cases = a->session->governor->governor().case_base();
    const analysis::LintRun linted = analysis::lint_program(*a->explorer, run, a->program(), cases, a->space, options);
    if (linted.failed) {
        report_error(common, code::run, run.scenarios[linted.failed->first].name, linted.failed->second.message);
        return bad_input;
    }
    const std::vector<analysis::Finding>& findings = linted.findings;
    const render::LintView view{findings, linted.judgements, a->explorer->constraints(), run, a->program(), cases,
                                a->catalogue ? &a->catalogue->info : nullptr, a->session->sources(), options};
    if (o.format == "json")
        fmt::print("{}\n", render::lint_json(view).dump(2));
    else
        fmt::print("{}", render::lint_text(view));
    // Allowed findings pass; a warning or an error fails.
    const bool pass = std::all_of(linted.judgements.begin(), linted.judgements.end(),
                                  [](const analysis::Judgement& j) { return j.verdict == analysis::Verdict::allowed; });
    return pass ? ok : failed;
}

}  // namespace ethos::cli
