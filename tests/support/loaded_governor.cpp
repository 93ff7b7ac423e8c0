#include "loaded_governor.hpp"

#include <doctest/doctest.h>

#include "engine/checker/program.hpp"
#include "engine/governor/request.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::test {

std::unique_ptr<LoadedGovernor> load_governor(const std::filesystem::path& policy, const std::optional<std::string>& kb, kb::Method method) {
    auto l = std::make_unique<LoadedGovernor>();
    Diagnostics diags;
    auto program = check::load_program(l->sources, policy.string(), {ETHOS_STDLIB_DIR}, diags);
    auto checked = check::check_program(std::move(program), l->sources, {.warn_unused = false}, diags);
    for (const auto& d : diags.sorted(l->sources)) l->problems += render_text(d, l->sources);
    if (diags.has_errors()) return l;
    auto compiled = graph::compile_governor(checked, l->sources);
    if (!compiled) {
        l->problems += compiled.error().message;
        return l;
    }
    l->governor = std::make_unique<governor::Governor>(std::move(compiled).value(), kb, method, &l->sources);
    return l;
}

governor::Decision LoadedGovernor::decide(const nlohmann::json& request) {
    REQUIRE(governor);
    auto r = governor::decode_request(governor->program(), request, "");
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.error().message));
    return governor->decide(r->blackboard, r->candidates, r->traits);
}

}  // namespace ethos::test
