// Fuzz target: a run of scenarios/case1.scenario with fuzzed settings, the session (the scenario
// file with its policy, case base and governor, as ethos::Scenarios, and the governor's
// workspace) built once. The input is lines, each one command-line setting:
//   NAME=VALUE       as `ethos run --set NAME=VALUE` (a world param or a character trait)
//   steps=N          as `--steps N`, capped at 64 steps so that a run stays fast
//   character=NAME   as `--character NAME`
// A setting the command line would reject is skipped. The run, its expectations and its text
// and JSON renderings must all complete.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "api/access.hpp"
#include "common.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/settings.hpp"
#include "render/run_json.hpp"
#include "render/run_text.hpp"

namespace {

using namespace ethos;

constexpr std::int64_t step_cap = 64;

// The scenarios loaded once; each input gets a Runner of its own. A run here needs more than
// Runner::timeline gives (settings, expectations, the trace), so the run program and the
// runner's interpreter come through detail::Access.
struct Session {
    Scenarios scenarios;
    const detail::ScenariosData& data;

    explicit Session(Scenarios s) : scenarios(std::move(s)), data(*detail::Access::data(scenarios)) {}

    const scenario::RunProgram& run() const { return data.run; }
    const governor::Program& program() const { return data.policy_data->program(); }
    const SourceSet* sources() const { return data.policy_data->sources.get(); }
};

Session& session() {
    static Session s(fuzz::load_scenarios(fuzz::source_dir() / "scenarios" / "case1.scenario"));
    return s;
}

// The scenario declared by case1.scenario itself (its imports declare none).
std::uint32_t case1(const Session& s) {
    for (std::uint32_t i = 0; i < s.run().scenarios.size(); ++i)
        if (s.run().scenarios[i].name == "case1") return i;
    fuzz::finding("case1.scenario has no scenario case1");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Session& s = session();
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> lines;
    for (std::size_t start = 0; start <= text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    Runner runner(s.scenarios);
    scenario::Interpreter& interpreter = detail::Access::data(runner).interpreter;
    std::optional<std::string> character;
    for (const std::string& line : lines)
        if (line.starts_with("character=")) character = line.substr(10);
    auto setup = interpreter.setup(case1(s), character);
    if (!setup) return 0;
    setup->steps = std::min(setup->steps, step_cap);
    for (const std::string& line : lines) {
        if (line.empty() || line.starts_with("character=")) continue;
        if (line.starts_with("steps=")) {
            auto steps = scenario::parse_steps(line.substr(6));
            if (steps) setup->steps = std::min(steps.value(), step_cap);
            continue;
        }
        (void)scenario::apply_set(s.run(), s.program(), setup.value(), line);
    }
    const scenario::Trace trace = interpreter.run(setup.value());
    (void)interpreter.expectations(setup.value(), trace);
    (void)render::run_text(trace, s.program());
    (void)render::run_json(trace, s.program(), s.sources()).dump();
    return 0;
}
