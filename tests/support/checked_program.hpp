// A file loaded with its imports and checked, as the engine-level tests start from it: the
// diagnostics are rendered into `problems`, and the program is returned only without errors.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "engine/checker/program.hpp"

namespace ethos::test {

std::optional<check::CheckedProgram> load_checked(SourceSet& sources, const std::filesystem::path& file,
                                                  const check::LoadOptions& options, std::string& problems);

}  // namespace ethos::test
