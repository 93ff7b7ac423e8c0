#include "loaded_governor.hpp"

#include <doctest/doctest.h>

#include "ethos/json.hpp"

namespace ethos::test {

std::unique_ptr<LoadedGovernor> load_governor(const std::filesystem::path& policy, const std::optional<std::string>& kb, Retrieval method) {
    auto l = std::make_unique<LoadedGovernor>();
    LoadOptions options;
    if (kb) options.case_base = *kb;
    options.retrieval = method;
    options.require_knowledge = false;
    Loaded<Policy> loaded = Policy::load(policy, options);
    l->problems = loaded.text();
    if (!loaded) return l;
    l->policy = std::move(loaded.value);
    l->decider.emplace(*l->policy);
    l->governor = &detail::Access::workspace(*l->decider);
    return l;
}

governor::Decision LoadedGovernor::decide(const nlohmann::json& request) {
    REQUIRE(governor);
    auto r = read_request(*policy, request);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.error().message));
    std::vector<std::uint32_t> candidates;
    for (Behaviour b : r->candidates) candidates.push_back(b.index);
    return governor->decide(detail::Access::data(r->blackboard).values, candidates, r->character.traits);
}

}  // namespace ethos::test
