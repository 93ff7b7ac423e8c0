// A scenario file loaded through the public API with its policy (or `policy` instead), and one
// thread's governor workspace over it: what the engine-level tests of runs and analyses start from.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "api/access.hpp"
#include "ethos/scenarios.hpp"

namespace ethos::test {

struct LoadedRun {
    std::optional<Scenarios> scenarios;
    const graph::RunProgram* run = nullptr;           // the scenarios' program; null when loading failed
    std::unique_ptr<governor::Workspace> governor;
    std::string problems;   // diagnostics and load errors, empty when all went well
};

std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy = std::nullopt);

}  // namespace ethos::test
