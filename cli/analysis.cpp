#include "cli/analysis.hpp"

#include "cli/report.hpp"

#include <algorithm>

#include <charconv>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ethos::cli {

namespace {

// `--fix TRAIT=VALUE`: pins the trait to a value in its range.
bool apply_fix(const Common& common, analysis::Box& space, const governor::Program& p, const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
        report_error(common, code::bad_value, fmt::format("--fix {}", text), "expected TRAIT=VALUE");
        return false;
    }
    const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
    std::size_t t = 0;
    while (t < p.traits.size() && p.traits[t].name != name) ++t;
    if (t == p.traits.size()) {
        std::vector<std::string> names;
        for (const graph::TraitDesc& d : p.traits) names.push_back(d.name);
        report_error(common, code::no_such, fmt::format("--fix {}", text), fmt::format("the policy has no trait `{}`; it has {}", name, fmt::join(names, ", ")));
        return false;
    }
    const graph::TraitDesc& trait = p.traits[t];
    double x = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), x);
    if (value.empty() || ec != std::errc{} || end != value.data() + value.size() || !std::isfinite(x)) {
        report_error(common, code::bad_value, fmt::format("--fix {}", text), fmt::format("expected a number for trait `{}`, found `{}`", name, value));
        return false;
    }
    if (x < trait.lo || x > trait.hi || (trait.integer && x != std::floor(x))) {
        report_error(common, code::bad_value, fmt::format("--fix {}", text), fmt::format("trait `{}` takes {} in [{}, {}]", name, trait.integer ? "an int" : "a number", fmt::format("{}", trait.lo), fmt::format("{}", trait.hi)));
        return false;
    }
    space.traits[t] = {{x + 0.0, analysis::no_reason}, {x + 0.0, analysis::no_reason}};
    return true;
}

}  // namespace

const analysis::Exploration* Analysis::exploration(std::uint32_t scenario) {
    auto it = explored.find(scenario);
    if (it != explored.end()) return &it->second;
    auto ex = explorer->explore(scenario, space);
    if (!ex) {
        report_error(common, code::run, session->run.scenarios[scenario].name, ex.error().message);
        return nullptr;
    }
    return &explored.emplace(scenario, std::move(ex).value()).first->second;
}

std::unique_ptr<Analysis> open_analysis(const Common& common, const AnalysisFlags& o, int& exit) {
    auto a = std::make_unique<Analysis>();
    a->common = common;
    a->session = open_session(common, {o.file, o.policy, o.kb}, exit);
    if (!a->session) return nullptr;
    exit = bad_input;
    const scenario::RunProgram& run = a->session->run;
    if (run.scenarios.empty()) {
        report_error(common, code::nothing, o.file, "the program declares no scenario to analyse");
        return nullptr;
    }
    a->explorer = std::make_unique<analysis::Explorer>(run, *a->session->governor, *a->session->interpreter);
    if (auto shape = a->explorer->shape_error()) {
        if (shape->located) report_error_at(common, code::shape, a->session->sources(), shape->where, shape->message);
        else report_error(common, code::shape, o.file, shape->message);
        return nullptr;
    }
    a->space = analysis::whole_space(a->program().traits);
    std::vector<std::string> fixed;   // a trait pinned twice is ambiguous, even to the same value
    for (const std::string& fix : o.fixes) {
        const std::string trait = fix.substr(0, fix.find('='));
        if (std::find(fixed.begin(), fixed.end(), trait) != fixed.end()) {
            report_error(common, code::bad_value, fmt::format("--fix {}", fix), fmt::format("trait `{}` is fixed twice; give it one value", trait));
            return nullptr;
        }
        fixed.push_back(trait);
        if (!apply_fix(common, a->space, a->program(), fix)) return nullptr;
    }
    if (!o.catalogue.empty()) {
        for (const scenario::CatalogueDesc& c : run.catalogues)
            if (c.name == o.catalogue) a->catalogue = &c;
        if (!a->catalogue) {
            std::vector<std::string> names;
            for (const scenario::CatalogueDesc& c : run.catalogues) names.push_back(c.name);
            report_error(common, code::no_such, fmt::format("--catalogue {}", o.catalogue), fmt::format("the program has no such catalogue; it has {}", names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
            return nullptr;
        }
    } else if (run.catalogues.size() == 1) {
        a->catalogue = &run.catalogues[0];
    } else if (run.tables.size() == 1) {
        a->catalogue = &run.catalogues[run.tables[0].catalogue];
    }
    exit = ok;
    return a;
}

std::optional<std::uint32_t> scenario_named(const Analysis& a, const std::string& name, const std::string& flag) {
    const scenario::RunProgram& run = a.session->run;
    std::vector<std::string> names;
    for (std::uint32_t i = 0; i < run.scenarios.size(); ++i) {
        if (run.scenarios[i].name == name) return i;
        names.push_back(run.scenarios[i].name);
    }
    report_error(a.common, code::no_such, flag, fmt::format("the program has no scenario `{}`; it has {}", name, fmt::join(names, ", ")));
    return std::nullopt;
}

}  // namespace ethos::cli
