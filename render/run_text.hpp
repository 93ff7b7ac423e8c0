// Renderers of a scenario run: the paper's timeline figure (what each agent said, what the deciding
// agent did, what the governor recommended, step by step) as plain text, followed by the
// governor's explanations, the notes and the fault. Nothing here knows any domain: the rows come
// from the trace's agents and the codes from the program's short codes.
//
// The pieces shared with the SVG renderer (run_svg.hpp) are declared here too.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph/graph.hpp"
#include "engine/scenario/trace.hpp"

namespace ethos::render {

// The run as a header, a timeline table (one row per step in which a message was sent or a
// decision taken), the explanations of every decision, the notes and the fault. Deterministic;
// ASCII except for the trace's own strings.
std::string run_text(const scenario::Trace& trace, const governor::Program& program);

// ------------------------------------------------------------------ shared with run_svg

// One row of the timeline: a non-sink agent that sent a message or asked the governor.
struct TimelineLane {
    std::uint32_t agent = 0;      // index into Trace::agents
    std::string label;            // its name, or its id when names repeat
    bool decides = false;         // it asked the governor at least once
};

struct RunTimeline {
    std::vector<TimelineLane> lanes;    // in activation order
    std::vector<std::int64_t> steps;    // ascending: the steps in which something happened
    std::size_t deciders = 0;           // how many lanes decide
};

RunTimeline run_timeline(const scenario::Trace& trace);

// The agent's label: its declared name when no other agent has it, else its id, else "agent N".
std::string agent_label(const scenario::Trace& trace, std::uint32_t agent);
// The behaviour's short code, or its name when it has none.
std::string behaviour_code(const governor::Program& program, std::uint32_t behaviour);
// A value as the language shows it, but a string in single quotes, on one line (graph::display_text).
std::string value_text(const graph::Value& v, const governor::Program& program);
// A trait value: `4` when integral, else the shortest round-trip form (`4.5`).
std::string trait_text(double x);
// "careful (caution 4, safety 7, boldness 5)"; "custom (...)"; the bare name without traits.
std::string character_text(const scenario::Trace& trace);

// Text helpers, all UTF-8 aware: control characters become spaces, invalid bytes become '?'.
std::string one_line(std::string_view s);
std::size_t text_width(std::string_view s);                   // in code points
std::string shorten(std::string_view s, std::size_t max);     // first `max` code points, "..." if cut

}  // namespace ethos::render
