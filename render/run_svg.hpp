// The timeline of a scenario run as an SVG figure, like the paper's timelines figure: steps along
// the x axis; one row per message-sending agent (its messages), one per deciding agent (the
// behaviour it executed) and one for the governor (the candidates, the recommended ones solid,
// those of desirability 0 faded and struck). Nothing here knows any domain.
#pragma once

#include <string>

#include "engine/graph/graph.hpp"
#include "engine/scenario/trace.hpp"

namespace ethos::render {

// A standalone SVG document (with its XML declaration). Well-formed XML whatever the trace's
// strings hold; integer coordinates only, so the output is the same on every machine.
std::string run_svg(const scenario::Trace& trace, const governor::Program& program);

}  // namespace ethos::render
