// A scenario file loaded through the public API with its policy (or `policy` instead), and one
// Runner over it, whose interpreter and governor workspace the engine-level tests of runs and
// analyses use.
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
    std::optional<Runner> runner;
    // The scenarios' program, and the runner's workspace and interpreter; null when loading failed.
    const scenario::RunProgram* run = nullptr;
    governor::Workspace* governor = nullptr;
    scenario::Interpreter* interpreter = nullptr;
    std::string problems;   // diagnostics and load errors, empty when all went well
};

// `policy` and `case_base` replace the scenario's policy and its case file, as --policy and --kb do.
std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy = std::nullopt,
                                    const std::optional<std::filesystem::path>& case_base = std::nullopt);

}  // namespace ethos::test
