#include "loaded_run.hpp"

namespace ethos::test {

std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy,
                                    const std::optional<std::filesystem::path>& case_base) {
    auto l = std::make_unique<LoadedRun>();
    ScenarioOptions options;
    options.policy = policy;
    options.case_base = case_base;
    Loaded<Scenarios> loaded = Scenarios::load(scenario, options);
    l->problems = loaded.text();
    if (!loaded) return l;
    l->scenarios = std::move(loaded.value);
    const auto& data = detail::Access::data(*l->scenarios);
    l->run = &data->run;
    l->runner.emplace(*l->scenarios);
    l->governor = &detail::Access::data(*l->runner).workspace;
    l->interpreter = &detail::Access::data(*l->runner).interpreter;
    return l;
}

}  // namespace ethos::test
