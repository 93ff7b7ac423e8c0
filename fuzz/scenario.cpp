// Fuzz target: a run of scenarios/case1.scenario with fuzzed settings, the session (policy, case
// base, governor) built once. The input is lines, each one command-line setting:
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

#include "common.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/settings.hpp"
#include "render/run_json.hpp"
#include "render/run_text.hpp"

namespace {

using namespace ethos;

constexpr std::int64_t step_cap = 64;

struct Session {
    std::unique_ptr<fuzz::Compiled> compiled;
    graph::RunProgram run;
    std::unique_ptr<governor::Governor> governor;
};

Session& session() {
    static Session s = [] {
        Session out;
        out.compiled = fuzz::load_checked(fuzz::source_dir() / "scenarios" / "case1.scenario");
        auto run = graph::compile_run(*out.compiled->checked, out.compiled->sources);
        if (!run) fuzz::finding("case1.scenario does not compile", run.error().message);
        out.run = std::move(run).value();
        out.governor = std::make_unique<governor::Governor>(std::move(out.run.governor), std::nullopt, kb::Method::kd_tree,
                                                            &out.compiled->sources);
        if (out.governor->knowledge_error()) fuzz::finding("the facility case base does not load", *out.governor->knowledge_error());
        return out;
    }();
    return s;
}

// The scenario declared by case1.scenario itself (its imports declare none).
std::uint32_t case1(const Session& s) {
    for (std::uint32_t i = 0; i < s.run.scenarios.size(); ++i)
        if (s.run.scenarios[i].name == "case1") return i;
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
    scenario::Interpreter interpreter(s.run, *s.governor);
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
        (void)scenario::apply_set(s.run, s.governor->program(), setup.value(), line);
    }
    const scenario::Trace trace = interpreter.run(setup.value());
    (void)interpreter.expectations(setup.value(), trace);
    (void)render::run_text(trace, s.governor->program());
    (void)render::run_json(trace, s.governor->program(), &s.compiled->sources).dump();
    return 0;
}
