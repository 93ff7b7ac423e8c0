// A scenario run as JSON, with the field names of the reference traces (traces/SCHEMA.md) where
// the two describe the same thing: timeline, decisions (step, candidates, recommended,
// executed, tie_break), messages, records and final_state.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/scenario/trace.hpp"

namespace ethos::render {

nlohmann::ordered_json run_json(const scenario::Trace& trace, const governor::Program& p, const SourceSet* sources = nullptr);

}  // namespace ethos::render
