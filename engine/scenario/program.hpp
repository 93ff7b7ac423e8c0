// The scenario half lowered for the interpreter: a world's params and agents, their handlers as
// blocks of statements over the world's own evaluation graph, and the scenarios that run it.
// Expressions are graph nodes like the governor's (same operations, same folding); what only a
// running world can do (mailboxes, `decide`, the finished run) is an `Op::host` node.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/catalogue/catalogue.hpp"
#include "engine/governor/program.hpp"
#include "engine/graph/graph.hpp"

namespace ethos::scenario {

using graph::InputType;
using graph::no_node;
using graph::NodeId;

struct Stmt {
    enum class Kind : std::uint8_t { eval, let, assign, if_, for_, propose, end };
    enum class Assign : std::uint8_t { set, add, sub };
    Kind kind = Kind::eval;
    NodeId value = no_node;                  // eval/let/assign value, for source, proposed behaviour, end reason
    std::uint32_t slot = 0;                  // let, for: the local; assign: the state slot
    std::vector<std::uint32_t> path;         // assign: field indices, outermost first (0 for an element)
    std::vector<NodeId> path_index;          // assign: per step of `path`, the index of an element `[i]`, else no_node
    std::uint32_t current = 0;               // assign with `+=`/`-=`: the local holding the place's value, which `value` reads
    Assign op = Assign::set;
    std::vector<std::pair<NodeId, std::uint32_t>> branches;   // if: condition (no_node: else) → block
    std::uint32_t body = 0;                  // for: the block
    Range range;
};

struct Block {
    std::vector<Stmt> stmts;
};

struct ParamDesc {
    std::string name;
    InputType type;                          // with its declared range (type.lo, type.hi)
    NodeId default_value = no_node;
};

struct AgentProgram {
    std::string name;
    std::string id;
    bool sink = false;
    bool receives = false;
    std::vector<std::string> vars;           // state slots first_slot .. first_slot + vars.size()
    std::vector<NodeId> inits;
    std::uint32_t first_slot = 0;
    std::optional<std::uint32_t> on_step;    // block
    std::vector<std::optional<std::uint32_t>> on_behaviour;   // per behaviour: block
};

struct WorldProgram {
    std::string name;
    std::vector<ParamDesc> params;           // state slots 0 .. params.size()
    std::vector<AgentProgram> agents;        // in activation order
    std::uint32_t state_slots = 0;
    std::int64_t steps = 0;
};

struct ExpectDesc {
    NodeId check = no_node;
    NodeId lhs = no_node, rhs = no_node;     // the operands when the expectation is a comparison
    std::string text;                        // the expression as written
    Range range;
};

struct ScenarioDesc {
    std::string name;
    std::string doc;
    std::uint32_t world = 0;
    // The policy file it runs with, as loaded (its `policy "…"`, the table's `policy:`, or --policy):
    // the compiler gives the text as written; the API (api/scenarios.cpp) replaces it by the file
    // found, from the root of the project that holds it.
    std::string policy;
    std::string character;                   // empty: none named
    std::vector<std::pair<std::uint32_t, NodeId>> param_sets;  // param → value
    std::vector<std::pair<std::uint32_t, NodeId>> trait_sets;  // trait → value
    std::optional<std::int64_t> steps;
    NodeId seed = no_node;                   // its `seed` (an int constant), if any
    std::vector<ExpectDesc> expects;
    Range range;
};

struct CatalogueDesc {
    std::string name;
    std::string doc;
    catalogue::CatalogueInfo info;               // the entries and their patterns
};

struct TableDesc {
    std::string name;
    std::string doc;
    std::uint32_t catalogue = 0;             // index in RunProgram::catalogues
    std::vector<std::uint32_t> scenarios;    // indices in RunProgram::scenarios
    std::vector<std::string> characters;
    Range range;
};

// One governor with everything that runs it.
struct RunProgram {
    governor::Program governor;              // moved into the governor::Governor that runs it
    graph::Graph graph;                      // the worlds' and scenarios' expressions
    std::vector<Block> blocks;
    std::vector<WorldProgram> worlds;
    std::vector<ScenarioDesc> scenarios;
    std::vector<CatalogueDesc> catalogues;
    std::vector<TableDesc> tables;

};

}  // namespace ethos::scenario
