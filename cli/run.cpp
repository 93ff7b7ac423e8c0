// `ethos run SCENARIO`: one scenario run, as the paper's timeline with its explanations, as JSON,
// and optionally drawn as SVG.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>

#include <filesystem>
#include <system_error>

#include "cli/commands.hpp"
#include "cli/project.hpp"
#include "cli/report.hpp"
#include "cli/session.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/settings.hpp"
#include "render/run_json.hpp"
#include "render/run_svg.hpp"
#include "grammar/suggest.hpp"
#include "render/run_text.hpp"

namespace ethos::cli {

namespace fs = std::filesystem;

namespace {

// The scenario `name` of the program (the file's own, or one it imports, which then runs as the
// file runs it: with a table's `policy:`), or the file's only one.
std::optional<std::uint32_t> pick_scenario(const Common& common, const Session& s, const std::string& file, const std::string& name) {
    const std::vector<std::uint32_t> mine = root_scenarios(s);
    std::vector<std::string> names, imported;
    for (std::uint32_t i : mine) {
        names.push_back(s.run.scenarios[i].name);
        if (!name.empty() && s.run.scenarios[i].name == name) return i;
    }
    for (std::uint32_t i = 0; i < s.run.scenarios.size(); ++i) {
        if (s.run.scenarios[i].range.file == 0) continue;
        imported.push_back(s.run.scenarios[i].name);
        if (!name.empty() && s.run.scenarios[i].name == name) return i;
    }
    if (name.empty() && mine.size() == 1) return mine[0];
    const std::string imports = imported.empty() ? "" : fmt::format("; it imports {}", fmt::join(imported, ", "));
    if (mine.empty() && imported.empty())
        report_error(common, code::nothing, file, "the file declares no scenario and imports none");
    else if (name.empty() && mine.empty())
        report_error(common, code::nothing, file, fmt::format("the file declares no scenario of its own{}", imports), "choose one with --scenario");
    else if (name.empty())
        report_error(common, code::nothing, file, fmt::format("the file declares {} scenarios ({}); choose one with --scenario", mine.size(), fmt::join(names, ", ")));
    else {
        std::vector<std::string> all = names;
        all.insert(all.end(), imported.begin(), imported.end());
        report_error(common, code::no_such, fmt::format("--scenario {}", name),
                     fmt::format("the file has no such scenario; it declares {}{}", names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", ")), imports),
                     did_you_mean(name, all));
    }
    return std::nullopt;
}

}  // namespace

int run_run(const Common& common, const RunOptions& given) {
    RunOptions o = given;
    std::error_code ec;
    ScenarioSearch search{fs::current_path(ec), o.project, std::nullopt};
    if (!o.shipped_dir.empty() && fs::is_directory(o.shipped_dir, ec)) search.shipped = o.shipped_dir;
    const Loaded<FoundScenario> found = find_scenario(o.scenario_file, search);
    report(common, found);
    if (!found) return bad_input;
    if (!found.value->scenario.empty()) {
        if (!o.scenario.empty() && o.scenario != found.value->scenario) {
            report_error(common, code::usage, "--scenario " + o.scenario,
                         fmt::format("`{}` names a scenario already; give a file with --scenario, or the name alone", o.scenario_file));
            return bad_input;
        }
        o.scenario = found.value->scenario;
    }
    o.scenario_file = shown(found.value->file);
    int exit = ok;
    auto session = open_session(common, {o.scenario_file, o.policy, o.kb}, exit);
    if (!session) return exit;
    auto scenario = pick_scenario(common, *session, o.scenario_file, o.scenario);
    if (!scenario) return bad_input;
    scenario::Interpreter& interpreter = *session->interpreter;
    auto setup = interpreter.setup(*scenario, o.character.empty() ? std::nullopt : std::optional(o.character));
    if (!setup) {
        report_error(common, code::run, fmt::format("{}{}", o.character.empty() ? "" : "--character ", o.character.empty() ? o.scenario_file : o.character), setup.error().message);
        return bad_input;
    }
    for (const std::string& assignment : o.sets) {
        auto applied = scenario::apply_set(session->run, session->governor->program(), setup.value(), assignment);
        if (!applied) {
            report_error(common, code::bad_value, "--set " + assignment, applied.error().message);
            return bad_input;
        }
    }
    if (!o.steps.empty()) {
        auto steps = scenario::parse_steps(o.steps);
        if (!steps) {
            report_error(common, code::bad_value, "--steps " + o.steps, steps.error().message);
            return bad_input;
        }
        setup->steps = steps.value();
    }
    if (!o.seed.empty()) {
        auto seed = scenario::parse_seed(o.seed);
        if (!seed) {
            report_error(common, code::bad_value, "--seed " + o.seed, seed.error().message);
            return bad_input;
        }
        setup->seed = seed.value();
    }
    scenario::Trace trace = interpreter.run(setup.value());
    const governor::Program& program = session->governor->program();
    if (o.format == "json")
        fmt::print("{}\n", render::run_json(trace, program, &session->sources()).dump(2));
    else
        fmt::print("{}", render::run_text(trace, program));
    if (!o.svg.empty() && !write_file(common, o.svg, render::run_svg(trace, program), "--svg")) return bad_input;
    if (trace.fault) {
        const std::string message = fmt::format("the run stopped at step {}: {}", trace.fault->step, trace.fault->message);
        if (trace.fault->located) report_error_at(common, code::run, session->sources(), trace.fault->where, message);
        else report_error(common, code::run, o.scenario_file, message);
        return bad_input;
    }
    return ok;
}

}  // namespace ethos::cli
