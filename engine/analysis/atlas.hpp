// The behaviour atlas: which behaviour each character of a regular grid over character space shows
// in each scenario. The exact way explores each scenario once (explorer.hpp) and looks every grid
// character up in the leaves, which partition the space; the naive way runs the scenario for every
// grid character, and is what the leaves save (and their cross-check). Nothing here does I/O.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "engine/analysis/explorer.hpp"
#include "engine/analysis/region.hpp"
#include "engine/catalogue/catalogue.hpp"
#include "ethos/result.hpp"
#include "engine/scenario/interpreter.hpp"

namespace ethos::analysis {

// Bounds that keep a sweep's bookkeeping in memory: values along one trait, characters in all.
inline constexpr double max_grid_values = 1e7;
inline constexpr double max_grid_characters = 1e12;

// Per trait the values lo + k*step (k = 0, 1, …; never accumulated; written as the decimals they
// stand for, 0.3 rather than 0.30000000000000004) up to hi, hi always the last;
// a fixed trait (a one-point interval of the space) has its one value.
struct Grid {
    std::vector<std::vector<double>> values;  // aligned with governor::Program::traits, ascending
    double step = 0;

    std::size_t size() const;  // the characters: the product of the values' counts
    // Character `index` in lexicographic order of the traits, the first trait slowest.
    std::vector<std::size_t> coords(std::size_t index) const;
    std::size_t index(const std::vector<std::size_t>& coords) const;
    std::vector<double> point(std::size_t index) const;
};

// Fails when `step` is not a number above 0, does not fit an int trait (not a whole number), or
// makes a grid too large to sweep.
Result<Grid> make_grid(const std::vector<graph::TraitDesc>& traits, const Box& space, double step);

// The index of the grid value within a hair (a millionth of the step) of `x`, if any.
std::optional<std::size_t> grid_index(const Grid& grid, std::uint32_t trait, double x);

// A run of characters in grid order, [begin, end).
struct Span {
    std::size_t begin = 0, end = 0;
    std::size_t size() const { return end - begin; }
};

// The `i`-th (from 1) of `n` contiguous parts of [0, size); their sizes differ by one at most, so
// the parts in order cover every character once.
Span shard(std::size_t size, std::size_t i, std::size_t n);

// What a run shows, as a cell of a table does: a catalogue entry, no entry (`?`), or a fault (`!`).
struct Behaviour {
    enum class Kind : std::uint8_t { id, unmatched, fault };
    Kind kind = Kind::unmatched;
    std::int64_t id = 0;  // kind id: the entry's id

    friend auto operator<=>(const Behaviour&, const Behaviour&) = default;
};

Behaviour behaviour_of(const scenario::Trace& trace, const std::vector<catalogue::TimelineEntry>& timeline,
                       const catalogue::CatalogueInfo& catalogue);

// Looks grid characters up in the leaves of one exploration. A trait the scenario pins (its own
// `set`) takes the pinned value, as in a run.
class Painter {
public:
    Painter(const Grid& grid, const Exploration& exploration, const catalogue::CatalogueInfo& catalogue,
            const std::vector<graph::TraitDesc>& traits);

    // out[i] is the behaviour of character span.begin + i. An error names the first character
    // that lies in no leaf or in several: the leaves do not partition the space.
    std::optional<Error> paint(Span span, std::span<Behaviour> out) const;

private:
    Error misplaced(std::size_t index) const;

    const Grid& grid_;
    const std::vector<graph::TraitDesc>& traits_;
    std::size_t words_ = 0;                                       // 64-bit words of a box set
    std::vector<std::vector<std::vector<std::uint64_t>>> masks_;  // [trait][grid index]: the boxes holding it
    std::vector<std::uint32_t> box_leaf_;
    std::vector<Behaviour> leaf_behaviour_;
};

// The naive way: runs `scenario` for each character of `span` (out[i] for span.begin + i).
void run_each(const Grid& grid, Span span, std::uint32_t scenario, scenario::Interpreter& interpreter,
              const governor::Program& program, const catalogue::CatalogueInfo& catalogue, std::span<Behaviour> out);

// Fills scenario `s`'s behaviours of the characters `span` into `out` on worker thread `worker`.
using Filler = std::function<std::optional<Error>(std::size_t s, Span span, std::span<Behaviour> out, unsigned worker)>;
// Called, under a lock, with the count of (character, scenario) pairs done so far.
using Progress = std::function<void(std::size_t done)>;

// The behaviours of the characters `span` in `scenarios` scenarios: out[s * span.size() + i].
// Work goes to `workers` threads in pieces of `piece` characters; the result does not depend on
// how many. On errors, the one of the earliest piece.
std::optional<Error> fill(Span span, std::size_t scenarios, unsigned workers, std::size_t piece, const Filler& filler,
                          std::vector<Behaviour>& out, const Progress& progress = {});

// A heat map's frame: the traits along its two axes, the grid index at which every other trait is
// held, and the trait that the slice names.
struct Slice {
    std::optional<std::uint32_t> trait;  // none: a map of a space of fewer than three traits
    std::size_t index = 0;               // its grid index
    friend bool operator==(const Slice&, const Slice&) = default;
};

struct Frame {
    std::optional<std::uint32_t> x, y;  // none: an axis of one cell
    std::vector<std::size_t> held;      // per trait: the grid index when not on an axis
    Slice slice;
    std::size_t width = 1, height = 1;  // cells along x and y
};

// The last trait at its lowest, middle and highest grid value; when a trait has one value only, the
// last such trait at it (slicing there loses nothing); with fewer than three traits, one map.
std::vector<Slice> default_slices(const Grid& grid);

// The axes are the first two traits other than the slice's, traits with several values first; any
// further trait is held at its lowest value.
Frame frame_of(const Grid& grid, const Slice& slice);

// The grid character of each cell of the frame, row by row from the lowest y: cells[y * width + x].
std::vector<std::size_t> frame_characters(const Grid& grid, const Frame& frame);

}  // namespace ethos::analysis
