#include "loaded_run.hpp"

#include "engine/checker/program.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::test {

std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy) {
    auto l = std::make_unique<LoadedRun>();
    Diagnostics diags;
    check::LoadOptions options{ETHOS_STDLIB_DIR};
    options.policy_override = policy;
    auto program = check::load_program(l->sources, scenario.string(), options, diags);
    auto checked = check::check_program(std::move(program), l->sources, {.warn_unused = false}, diags);
    for (const auto& d : diags.sorted(l->sources)) l->problems += render_text(d, l->sources);
    if (diags.has_errors()) return l;
    auto compiled = graph::compile_run(checked, l->sources);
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
