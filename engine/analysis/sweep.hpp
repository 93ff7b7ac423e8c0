// `ethos sweep` as an engine call: every character of a span of the grid in each scenario, block
// by block on several threads, counted by behaviour, with the cells of the heat maps kept. The
// caller opens the outputs and prints; each finished block is handed to it in grid order, so that
// a CSV can be written as the sweep goes and memory stays small however large the sweep.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <vector>

#include "engine/analysis/atlas.hpp"

namespace ethos::analysis {

// Characters computed, then handed on, at a time.
inline constexpr std::size_t sweep_block = std::size_t{1} << 16;

struct SweepOptions {
    const Grid* grid = nullptr;
    Span span;                                      // the characters swept: the grid, or a shard of it
    const scenario::RunProgram* run = nullptr;         // names the scenarios in errors
    const governor::Program* program = nullptr;
    const catalogue::CatalogueInfo* catalogue = nullptr;
    std::vector<std::uint32_t> scenarios;           // distinct, in the order of the results
    unsigned jobs = 1;                              // threads
    // Exact: the leaves of one exploration of each scenario (aligned with `scenarios`) are looked
    // up. Naive: every character is run, on `interpreters[w]` for worker w.
    bool naive = false;
    std::vector<const Exploration*> explorations;   // exact only
    // Naive only: at least one interpreter, each over the same governor and run program; the
    // sweep runs on as many threads as there are, up to `jobs`…
    std::vector<scenario::Interpreter*> interpreters;
    // …and, given the governor they decide with, makes the ones missing for `jobs` threads itself.
    const governor::Governor* governor = nullptr;
    std::vector<Slice> maps;                        // heat maps whose cells to keep
    std::size_t block = sweep_block;                // characters per block handed on
};

// A heat map's cells, picked from the blocks as they pass.
struct HeatMapCells {
    Frame frame;
    std::vector<std::size_t> characters;            // frame_characters
    std::vector<std::vector<Behaviour>> cells;      // per scenario, aligned with `characters`
};

struct SweepResult {
    std::vector<std::map<Behaviour, std::size_t>> counts;   // per scenario: characters by behaviour
    std::vector<HeatMapCells> maps;                          // aligned with SweepOptions::maps
    std::size_t runs = 0;                                    // scenario runs it took
};

// Each block as it is done, in grid order: marks[s * part.size() + i] is scenario s's behaviour of
// character part.begin + i.
using BlockSink = std::function<void(Span part, const std::vector<Behaviour>& marks)>;

// The same result, and the same blocks, for any number of jobs. `progress` counts (character,
// scenario) pairs done across the whole span. An error is the first failing piece's (exact: the
// leaves do not partition the space).
Result<SweepResult> sweep(const SweepOptions& options, const BlockSink& on_block = {}, const Progress& progress = {});

}  // namespace ethos::analysis
