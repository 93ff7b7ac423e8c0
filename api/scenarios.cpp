// ethos::Scenarios and ethos::Runner: a scenario file through the pipeline, and its runs.
#include <fmt/format.h>

#include <algorithm>

#include "api/access.hpp"
#include "api/pipeline.hpp"
#include "engine/compiler/compiler.hpp"
#include "grammar/suggest.hpp"
#include "render/run_text.hpp"

namespace ethos {

using detail::ScenariosData;

Scenarios::Scenarios(std::shared_ptr<const ScenariosData> data) : data_(std::move(data)) {}

Loaded<Scenarios> Scenarios::load(const std::filesystem::path& file, const ScenarioOptions& options) {
    Loaded<Scenarios> out;
    pipeline::Files files;
    files.roots = {file.string()};
    files.stdlib = options.stdlib;
    files.import_path = options.import_path;
    files.policy_override = options.policy;
    files.warn_unused = false;
    pipeline::Checked checked = pipeline::check(files);
    out.problems = pipeline::problems(checked.diags, *checked.sources, &out.unlisted);
    if (!checked.ok()) return out;
    const check::CheckedProgram& program = checked.programs.front();
    auto data = std::make_shared<ScenariosData>();
    const bool idle = std::none_of(program.symbols.begin(), program.symbols.end(), [](const check::Symbol& x) {
        return x.module == 0 && (x.kind == check::SymbolKind::scenario || x.kind == check::SymbolKind::table);
    });
    if (idle && options.allow_idle) {
        data->sources = std::move(checked.sources);
        out.value = Scenarios(std::move(data));
        return out;
    }
    auto compiled = compiler::compile_run(program, *checked.sources);
    if (!compiled) {
        out.problems.push_back(pipeline::compile_problem(file.string(), compiled.error().message));
        return out;
    }
    data->run = std::move(compiled).value();
    auto policy = std::make_shared<detail::PolicyData>();
    policy->sources = std::move(checked.sources);
    pipeline::GovernorOptions g;
    if (options.case_base) g.case_base = options.case_base->string();
    policy->governor = pipeline::build_governor(std::move(data->run.governor), *policy->sources, g);
    data->run.governor = {};
    if (policy->governor->knowledge_error()) {
        out.problems.push_back(pipeline::knowledge_problem(*policy->governor, *policy->sources));
        return out;
    }
    detail::finish_policy(*policy);
    data->policy_data = policy;
    data->policy = detail::Access::make_policy(std::move(policy));
    out.value = Scenarios(std::move(data));
    return out;
}

bool Scenarios::has_governor() const { return data_->policy.has_value(); }
const Policy& Scenarios::policy() const { return *data_->policy; }

std::vector<std::string> Scenarios::scenarios() const {
    std::vector<std::string> out;
    for (const scenario::ScenarioDesc& s : data_->run.scenarios)
        if (s.range.file == 0) out.push_back(s.name);
    return out;
}

std::vector<std::string> Scenarios::tables() const {
    std::vector<std::string> out;
    for (const scenario::TableDesc& t : data_->run.tables)
        if (t.range.file == 0) out.push_back(t.name);
    return out;
}

Runner::Runner(const Scenarios& scenarios) : data_(std::make_unique<detail::RunnerData>(detail::Access::data(scenarios))) {}
Runner::~Runner() = default;
Runner::Runner(Runner&&) noexcept = default;
Runner& Runner::operator=(Runner&&) noexcept = default;

Result<std::string> Runner::timeline(std::string_view name, std::optional<std::string_view> character) {
    const scenario::RunProgram& run = data_->scenarios->run;
    const auto it = std::find_if(run.scenarios.begin(), run.scenarios.end(), [&](const scenario::ScenarioDesc& s) { return s.name == name; });
    if (it == run.scenarios.end()) return Error{fmt::format("there is no {}", named("scenario", name))};
    auto setup = data_->interpreter.setup(static_cast<std::uint32_t>(it - run.scenarios.begin()),
                                          character ? std::optional<std::string>(std::string(*character)) : std::nullopt);
    if (!setup) return setup.error();
    const scenario::Trace trace = data_->interpreter.run(setup.value());
    return render::run_text(trace, data_->workspace.program());
}

}  // namespace ethos
