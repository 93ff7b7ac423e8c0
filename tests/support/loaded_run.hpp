// A scenario file loaded, checked and compiled with its policy (or `policy` instead), and its
// governor built: what the engine-level tests of runs and analyses start from.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "engine/governor/governor.hpp"
#include "engine/graph/world.hpp"
#include "grammar/source.hpp"

namespace ethos::test {

struct LoadedRun {
    SourceSet sources;
    std::optional<graph::RunProgram> run;
    std::unique_ptr<governor::Governor> governor;
    std::string problems;   // diagnostics and load errors, empty when all went well
};

std::unique_ptr<LoadedRun> load_run(const std::filesystem::path& scenario, const std::optional<std::filesystem::path>& policy = std::nullopt);

}  // namespace ethos::test
