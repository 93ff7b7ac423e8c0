// `--set NAME=VALUE` on the command line: a world param or a character trait, parsed against
// its declared type and range.
#pragma once

#include <string>

#include "engine/scenario/program.hpp"
#include "ethos/result.hpp"
#include "engine/scenario/interpreter.hpp"

namespace ethos::scenario {

// Applies one `NAME=VALUE` to the setup. Errors name the flag and say what was expected.
Result<bool> apply_set(const scenario::RunProgram& run, const governor::Program& program, Setup& setup,
                       const std::string& assignment);

// `--steps N`: from 1 to the checker's limit of a million.
Result<std::int64_t> parse_steps(const std::string& text);

// `--seed N`: an integer of any size (up to num::max_seed_digits digits), as decimal text.
Result<std::string> parse_seed(const std::string& text);

}  // namespace ethos::scenario
