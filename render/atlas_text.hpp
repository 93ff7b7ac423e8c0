// What `ethos sweep` says on the terminal when its atlas goes to files: the grid swept, how many
// characters show each behaviour in each scenario, and what was written; and its progress line.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/analysis/atlas.hpp"

namespace ethos::render {

struct SweepSummary {
    std::vector<std::string> traits;  // names, aligned with the grid's traits
    const analysis::Grid* grid = nullptr;
    analysis::Span span;  // the characters swept
    std::size_t shard = 1, shards = 1;
    bool naive = false;
    std::size_t runs = 0;  // scenario runs it took
    std::string catalogue;
    std::vector<std::string> scenarios;
    std::vector<std::map<analysis::Behaviour, std::size_t>> counts;  // per scenario: characters by behaviour
    std::vector<std::string> wrote;                                  // "atlas.csv", "18 heat maps in maps/"
};

std::string sweep_summary(const SweepSummary& s);

// A trait's grid values: `0 to 10 in steps of 2.5`, `0 to 9 in steps of 3, and 10`, `fixed at 5`.
std::string grid_values_text(const std::vector<double>& values, double step);

// `sweep [######------]  50%  3090903 of 6181806, 12 s left`, for a terminal line.
std::string progress_line(std::size_t done, std::size_t total, double seconds);

}  // namespace ethos::render
