// Tuning: the exact region of character space whose runs show every wanted behaviour, or the
// proof that there is none, with the thresholds that conflict. Built on the explorer's leaves:
// each want selects leaves of its scenario, the region is the intersection of their unions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/analysis/explorer.hpp"

namespace ethos::analysis {

// What a run must show: a catalogue behaviour, a timeline pattern, or an action at a step.
struct Want {
    std::uint32_t scenario = 0;
    std::optional<std::int64_t> behaviour;   // a catalogue entry's id
    std::optional<catalogue::TimelinePattern> pattern;   // else a timeline (the catalogue's format)
    std::int64_t step = 0;                   // else the behaviour executed at `step`
    std::uint32_t action = 0;
    std::string text;                        // as the user wrote it, e.g. `case1=2`
};

// Whether a run (a leaf) shows the wanted behaviour. `catalogue` is needed for behaviour ids.
bool satisfies(const Want& want, const Leaf& leaf, const catalogue::CatalogueInfo* catalogue);

// What else a scenario can do: one outcome (the catalogue behaviour of the run for a behaviour or
// timeline want, the action at the want's step for an action want; none: no match or no
// decision) with the characters that get it.
struct Outcome {
    std::optional<std::int64_t> id;          // behaviour id or action index
    std::vector<Box> region;
};

// Where the runs of some characters leave a wanted catalogue behaviour: at decision `index` of
// the pattern they do `got` (or end, or go on) where the behaviour needs `wanted`.
struct Departure {
    std::size_t index = 0;
    std::int64_t step = 0;                   // the step of the decision that differs (0: none)
    std::string got;                         // the run's entry, "" when the run ends there
    std::string wanted;                      // the pattern's entry, "" when the pattern ends there
    std::vector<Box> region;
};

struct WantAnswer {
    std::vector<Box> region;                 // the characters that satisfy this want alone
    std::vector<Outcome> outcomes;           // every outcome of its scenario, by id (none last)
    std::vector<Departure> departures;       // for a catalogue want no character satisfies
};

// Why two regions do not meet: along `trait`, everything in the left region lies at or below
// `left` and everything in the right one at or above `right` (left.value < right.value).
struct Separation {
    std::uint32_t trait = 0;
    Bound left, right;
    bool left_is_low = true;                 // false: the left region lies above the right one
};

struct Conflict {
    std::vector<std::size_t> left;           // wants whose common region ...
    std::size_t right = 0;                   // ... does not meet this want's
    std::vector<Separation> separations;     // deduplicated
};

struct TuneAnswer {
    std::vector<Box> region;                 // empty: no character
    std::vector<double> representative;      // a character inside the region, when there is one
    std::vector<WantAnswer> wants;           // aligned with the wants
    std::vector<std::size_t> impossible;     // wants no character satisfies even alone
    std::optional<Conflict> conflict;        // when every want is possible alone but not together
};

// `explorations[i]` must be the exploration of `wants[i].scenario` (the same one may repeat), made
// by `explorer`. Every bound of the answer that is not a trait's range names the earliest
// comparison that differs between the characters on its two sides and decides
// (Explorer::first_difference); those characters are the representative, where the box holds it, with the bound's trait
// at the bound and just past it (the box's middle in the traits where it does not hold it, or
// when there is no representative). A box of a want's region, outcome or departure is asked in the
// want's scenario; a box of the region in the scenario of the first want that the character past
// the bound misses (of the first whose run differs there, when it misses none). A bound where
// the two sides decide alike in every scenario asked is no_difference: another box of the same
// set goes on past it.
TuneAnswer tune(const std::vector<const Exploration*>& explorations, const std::vector<Want>& wants,
                const catalogue::CatalogueInfo* catalogue, const std::vector<graph::TraitDesc>& traits, Explorer& explorer);

// The character on the inside of a bound of `box` that tune asks about: `representative` where
// the box holds it, else the box's middle (analysis::simple_point), trait by trait.
std::vector<double> probe_point(const Box& box, const std::vector<double>& representative, const std::vector<graph::TraitDesc>& traits);

}  // namespace ethos::analysis
