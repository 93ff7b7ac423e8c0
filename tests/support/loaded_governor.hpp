// A policy file loaded, checked and compiled into its governor, and decisions asked of it with
// JSON requests in `ethos decide`'s format: what the tests of the PSRB evaluator start from.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/governor/governor.hpp"
#include "grammar/source.hpp"

namespace ethos::test {

struct LoadedGovernor {
    SourceSet sources;
    std::unique_ptr<governor::Governor> governor;
    std::string problems;   // diagnostics and compile errors, empty when all went well

    // Decodes `request` ({character, candidates, blackboard}) and decides; a request the governor
    // refuses fails the test.
    governor::Decision decide(const nlohmann::json& request);
};

// `kb` replaces the policy's case file, as `--kb` does.
std::unique_ptr<LoadedGovernor> load_governor(const std::filesystem::path& policy, const std::optional<std::string>& kb = std::nullopt,
                                              kb::Method method = kb::Method::brute_force);

}  // namespace ethos::test
