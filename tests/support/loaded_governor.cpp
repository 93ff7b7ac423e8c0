#include "loaded_governor.hpp"

#include <doctest/doctest.h>

#include "checked_program.hpp"
#include "engine/governor/request.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::test {

std::unique_ptr<LoadedGovernor> load_governor(const std::filesystem::path& policy, const std::optional<std::string>& kb, kb::Method method) {
    auto l = std::make_unique<LoadedGovernor>();
    const auto checked = load_checked(l->sources, policy, {ETHOS_STDLIB_DIR}, l->problems);
    if (!checked) return l;
    auto compiled = graph::compile_governor(*checked, l->sources);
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
