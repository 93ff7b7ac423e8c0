// `ethos run SCENARIO`: one scenario run, as the paper's timeline with its explanations, as JSON,
// and optionally drawn as SVG.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>

#include "cli/commands.hpp"
#include "cli/session.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/settings.hpp"
#include "render/run_json.hpp"
#include "render/run_svg.hpp"
#include "render/run_text.hpp"

namespace ethos::cli {

namespace {

// The scenario `name` of the file, or its only one.
std::optional<std::uint32_t> pick_scenario(const Session& s, const std::string& file, const std::string& name) {
    const std::vector<std::uint32_t> mine = root_scenarios(s);
    std::vector<std::string> names;
    for (std::uint32_t i : mine) {
        names.push_back(s.run.scenarios[i].name);
        if (!name.empty() && s.run.scenarios[i].name == name) return i;
    }
    if (name.empty() && mine.size() == 1) return mine[0];
    if (mine.empty())
        fmt::print(stderr, "{}: error: the file declares no scenario\n", file);
    else if (name.empty())
        fmt::print(stderr, "{}: error: the file declares {} scenarios ({}); choose one with --scenario\n", file, mine.size(),
                   fmt::join(names, ", "));
    else
        fmt::print(stderr, "--scenario {}: error: the file has no such scenario; it has {}\n", name, fmt::join(names, ", "));
    return std::nullopt;
}

}  // namespace

int run_run(const Common& common, const RunOptions& o) {
    int exit = ok;
    auto session = open_session(common, {o.scenario_file, o.policy, o.kb}, exit);
    if (!session) return exit;
    auto scenario = pick_scenario(*session, o.scenario_file, o.scenario);
    if (!scenario) return bad_input;
    scenario::Interpreter& interpreter = *session->interpreter;
    auto setup = interpreter.setup(*scenario, o.character.empty() ? std::nullopt : std::optional(o.character));
    if (!setup) {
        fmt::print(stderr, "{}{}: error: {}\n", o.character.empty() ? "" : "--character ", o.character.empty() ? o.scenario_file : o.character,
                   setup.error().message);
        return bad_input;
    }
    for (const std::string& assignment : o.sets) {
        auto applied = scenario::apply_set(session->run, session->governor->program(), setup.value(), assignment);
        if (!applied) {
            fmt::print(stderr, "error: {}\n", applied.error().message);
            return bad_input;
        }
    }
    if (!o.steps.empty()) {
        auto steps = scenario::parse_steps(o.steps);
        if (!steps) {
            fmt::print(stderr, "error: {}\n", steps.error().message);
            return bad_input;
        }
        setup->steps = steps.value();
    }
    scenario::Trace trace = interpreter.run(setup.value());
    trace.policy = o.policy.empty() ? trace.policy : o.policy;
    const governor::Program& program = session->governor->program();
    if (o.format == "json")
        fmt::print("{}\n", render::run_json(trace, program, &session->sources()).dump(2));
    else
        fmt::print("{}", render::run_text(trace, program));
    if (!o.svg.empty() && !write_file(o.svg, render::run_svg(trace, program), "--svg")) return bad_input;
    if (trace.fault) {
        const std::string where = trace.fault->located ? session->sources().position(trace.fault->where) + ": " : "";
        fmt::print(stderr, "{}error: the run stopped at step {}: {}\n", where, trace.fault->step, trace.fault->message);
        return bad_input;
    }
    return ok;
}

}  // namespace ethos::cli
