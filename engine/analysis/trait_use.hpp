// Where a character's traits reach in the governor's graph. The tuning analysis (explorer.hpp) is
// exact because a policy's traits reach a decision only through the PSRB thresholds, each a
// monotone function of one trait: then every threshold comparison holds on one side of a single
// breakpoint, which bisection over the doubles finds exactly. This pass proves that shape from
// the graph, or says where a policy leaves it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/governor/program.hpp"

namespace ethos::analysis {

struct TraitUse {
    std::uint64_t traits = 0;     // bit t: the value depends on trait t
    bool monotone = true;         // in each trait it depends on, never both rising and falling
};

// How the value of `node` depends on the traits (locals bound by `let` followed).
TraitUse trait_use(const graph::Graph& graph, graph::NodeId node);

struct ShapeError {
    std::string message;          // a whole sentence
    Range where;
    bool located = false;
};

// Nothing when every rule, utility, risk, traced value and knowledge-base query is free of traits
// and every threshold is a monotone function of at most one trait; else what breaks that.
std::optional<ShapeError> check_tunable(const governor::Program& program);

}  // namespace ethos::analysis
