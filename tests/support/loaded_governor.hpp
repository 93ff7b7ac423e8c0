// A policy loaded through the public API, with one Decider over it, and decisions asked of it
// with JSON requests in `ethos decide`'s format: what the tests of the PSRB evaluator start from.
// The engine's view (the program, the case base, the full reports) is the Decider's workspace.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/access.hpp"
#include "ethos/ethos.hpp"

namespace ethos::test {

struct LoadedGovernor {
    std::optional<Policy> policy;
    std::optional<Decider> decider;
    governor::Workspace* governor = nullptr;   // the decider's; null when loading failed
    std::string problems;   // diagnostics and load errors, empty when all went well

    // Decodes `request` ({character, candidates, blackboard}) and decides; a request the governor
    // refuses fails the test.
    governor::Decision decide(const nlohmann::json& request);
};

// `kb` replaces the policy's case file, as `--kb` does. A case base that cannot be read is kept
// as the governor's knowledge error (the rules alone decide), not a load failure.
std::unique_ptr<LoadedGovernor> load_governor(const std::filesystem::path& policy, const std::optional<std::string>& kb = std::nullopt,
                                              Retrieval method = Retrieval::brute_force);

}  // namespace ethos::test
