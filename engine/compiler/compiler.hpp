// Checked program → evaluation graphs: one `governor` declaration lowered to the governor's
// program, and the scenario half (worlds, scenarios, catalogues, tables) to the interpreter's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/checker/program.hpp"
#include "engine/governor/program.hpp"
#include "engine/scenario/program.hpp"
#include "ethos/result.hpp"

namespace ethos::compiler {

// Compiles the governor named `name` (or the program's only governor). The program must have
// passed the checker without errors.
Result<governor::Program> compile_governor(const check::CheckedProgram& program, const SourceSet& sources,
                                           const std::optional<std::string>& name = std::nullopt);

// The governor and the scenario half: worlds, scenarios, catalogues and tables.
Result<scenario::RunProgram> compile_run(const check::CheckedProgram& program, const SourceSet& sources,
                                         const std::optional<std::string>& name = std::nullopt);

// A constant whose folding faults (1/0, log(-1), an overflow): where it faults (the expression,
// or the constant when the fault has no place of its own), the constant's own place, and why.
struct ConstantFault {
    std::string constant;
    Range where;
    Range declared;
    std::string message;
    bool elsewhere = false;   // `where` lies outside the constant's declaration (in a function it calls)
};

// Folds every `const` of a checked program, whether a governor uses it or not, as compiling
// would: the constants that cannot be computed, in declaration order.
std::vector<ConstantFault> fold_constants(const check::CheckedProgram& program, const SourceSet& sources);

// `ethos dump --stage graph`: one line per node.
std::string dump_graph(const governor::Program& program, const SourceSet& sources);

}  // namespace ethos::compiler
