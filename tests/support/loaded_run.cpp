#include "loaded_run.hpp"

#include "checked_program.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::test {

std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy) {
    auto l = std::make_unique<LoadedRun>();
    check::LoadOptions options{ETHOS_STDLIB_DIR};
    options.policy_override = policy;
    const auto checked = load_checked(l->sources, scenario, options, l->problems);
    if (!checked) return l;
    auto compiled = graph::compile_run(*checked, l->sources);
    if (!compiled) {
        l->problems += compiled.error().message;
        return l;
    }
    l->run = std::move(compiled).value();
    l->governor = std::make_unique<governor::Governor>(std::move(l->run->governor), std::nullopt, kb::Method::kd_tree, &l->sources);
    if (l->governor->knowledge_error()) l->problems += *l->governor->knowledge_error();
    return l;
}

}  // namespace ethos::test
