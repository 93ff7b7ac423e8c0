// The neighbour selections (selection.hpp), one entry each.
#include "engine/knowledge/selection.hpp"

#include "engine/knowledge/named.hpp"

#include <algorithm>
#include <array>

namespace ethos::kb {
namespace {

std::size_t keep_nearest(std::span<const double> ranked, std::size_t k) { return std::min(k, ranked.size()); }

// Whole groups of equally distant cases, nearest first, each cut at k, taken while fewer than k
// are kept and fewer than the number of groups not yet taken: the loop of some Python simulators,
// which keeps fewer than k when few distinct distances remain (one group of 2 and one other: 2).
// Distances are grouped by exact equality, so a NaN is a group of its own.
std::size_t keep_distance_groups(std::span<const double> ranked, std::size_t k) {
    std::size_t groups = 0;
    for (std::size_t i = 0; i < ranked.size(); ++i)
        if (i == 0 || !(ranked[i] == ranked[i - 1])) ++groups;
    std::size_t kept = 0, taken = 0;
    while (kept < k && kept < groups - taken) {
        std::size_t end = kept + 1;   // the group that starts at `kept`
        while (end < ranked.size() && ranked[end] == ranked[kept]) ++end;
        kept = std::min(k, end);
        ++taken;
    }
    return kept;
}

constexpr std::array<SelectionEntry, 2> table{{
    {Selection::nearest, "nearest", false, keep_nearest,
     "the k nearest cases; of cases equally distant at the k-th place, the first in the case file (the default)"},
    {Selection::distance_groups, "distance_groups", true, keep_distance_groups,
     "whole groups of equally distant cases, nearest first and each cut at k, taken while fewer than k cases and fewer "
     "than the groups not yet taken are kept: fewer than k when few distinct distances remain, as the loop of some "
     "Python simulators does"},
}};

}  // namespace

std::span<const SelectionEntry> selections() { return table; }

const SelectionEntry& entry(Selection s) { return table[static_cast<std::size_t>(s)]; }

std::optional<Selection> selection_named(std::string_view name) {
    return named(table, name, &SelectionEntry::selection);
}

std::vector<std::string> selection_names() { return names(table); }

}  // namespace ethos::kb
