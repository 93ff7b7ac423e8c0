// Checked program → evaluation graph: the governor half of one `governor` declaration.
#pragma once

#include <optional>
#include <string>

#include "engine/checker/program.hpp"
#include "engine/graph/graph.hpp"
#include "engine/graph/world.hpp"
#include "ethos/result.hpp"

namespace ethos::graph {

// Compiles the governor named `name` (or the program's only governor). The program must have
// passed the checker without errors.
Result<GovernorProgram> compile_governor(const check::CheckedProgram& program, const SourceSet& sources,
                                         const std::optional<std::string>& name = std::nullopt);

// The governor and the scenario half: worlds, scenarios, catalogues and tables.
Result<RunProgram> compile_run(const check::CheckedProgram& program, const SourceSet& sources,
                               const std::optional<std::string>& name = std::nullopt);

// `ethos dump --stage graph`: one line per node.
std::string dump_graph(const GovernorProgram& program, const SourceSet& sources);

}  // namespace ethos::graph
