// A run's timeline (its decisions, in the format of engine/catalogue/catalogue.hpp) and the
// behaviour of the catalogue it matches.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/catalogue/catalogue.hpp"
#include "engine/graph/graph.hpp"
#include "engine/scenario/trace.hpp"

namespace ethos::scenario {

std::vector<catalogue::TimelineEntry> timeline_of(const Trace& trace, const governor::Program& program);

// `2 REM; 3 SNZ; 10 FUP {FUP:0,REC:0,CALL:0}`.
inline std::string timeline_text(const Trace& trace, const governor::Program& program) {
    return catalogue::timeline_text(timeline_of(trace, program));
}

}  // namespace ethos::scenario
