// The record of one scenario run: what every agent said, every governor decision with its full
// report, the notes, and the agents' state at the end. The interpreter writes it; renderers (text,
// JSON, SVG) and the behaviour catalogue read it. Nothing here knows any domain.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/governor/governor.hpp"
#include "engine/graph/value.hpp"

namespace ethos::scenario {

struct AgentDesc {
    std::string name;                 // as declared: `robot`
    std::string id;                   // as in messages: "robot1"
    bool sink = false;
};

struct Message {
    std::int64_t step = 0;            // 1-based step in which it was sent
    std::uint32_t from = 0, to = 0;   // agent indices
    std::string text;
};

struct Note {
    std::int64_t step = 0;
    std::uint32_t agent = 0;
    std::string text;
};

struct DecisionRecord {
    std::int64_t step = 0;
    std::uint32_t agent = 0;                                   // who asked
    std::vector<graph::Value> blackboard;                      // aligned with governor::Program::inputs
    governor::Decision decision;                               // candidates in proposal order
};

struct VarState {
    std::string name;
    graph::Value value;
};

// A run-time fault in the world (an index out of range, a `decide` with no candidate): the run
// stops at that step, and the trace keeps everything up to it.
struct RunFault {
    std::string message;
    Range where;
    bool located = false;
    std::int64_t step = 0;
};

// An episode ended by an agent's `end "reason";`: the run stops there, at once.
struct EpisodeEnd {
    std::string reason;
    std::int64_t step = 0;
    std::uint32_t agent = 0;          // who ended it
    Range where;                      // the `end` statement
};

struct Trace {
    std::string scenario;             // the scenario's name (or the world's when run bare)
    std::string description;          // the scenario's doc string
    std::string world;
    std::string policy;               // the policy file that ran, from its project's root (ScenarioDesc::policy)
    std::string governor;             // the governor's name
    std::string character;            // the character's name, or "custom" after --set of a trait
    std::vector<std::pair<std::string, double>> traits;        // in declaration order; an enum trait: its level's index
    std::vector<std::string> levels;                           // aligned with traits: an enum trait's level (its label), else ""
    std::vector<std::pair<std::string, graph::Value>> params;  // the world's params as run
    std::int64_t step_limit = 0;
    std::int64_t steps_run = 0;
    std::vector<AgentDesc> agents;    // in activation order
    std::vector<DecisionRecord> decisions;                     // in step order
    std::vector<Message> messages;                             // the message history
    std::vector<Note> notes;
    std::vector<std::vector<VarState>> final_state;            // per agent, its vars after the run
    std::optional<RunFault> fault;
    std::optional<EpisodeEnd> ended;                           // when an agent ended the run

    // The executed behaviour at `step`, if a decision was taken then.
    const DecisionRecord* decision_at(std::int64_t step) const {
        for (const DecisionRecord& d : decisions)
            if (d.step == step) return &d;
        return nullptr;
    }
};

}  // namespace ethos::scenario
