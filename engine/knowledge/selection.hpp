// The registry of neighbour selections: how many of a query's eligible cases, ranked nearest first
// (exact ties in file order), become its neighbours. A policy names one with the knowledge base's
// `select:`; each is one entry here, read by the checker (its names), retrieval (its rule) and
// docs/language.md (kept equal to this table by tests/selection_test.cpp). Adding a selection is
// an enumerator and an entry in selection.cpp, plus its tests and docs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ethos::kb {

enum class Selection : std::uint8_t { nearest, distance_groups };   // `selections` in selection.cpp, in order

struct SelectionEntry {
    Selection selection;
    std::string_view name;   // as a policy writes it
    // Whether the rule needs the distance of every eligible case (not only the k nearest): then
    // the kd-tree is not used for the query, which is scanned, with the same distances.
    bool needs_all;
    // How many of `ranked` (every eligible case's distance when needs_all, else at least the k
    // nearest and every case tied with the k-th; ascending, exact ties in file order) are kept.
    std::size_t (*keep)(std::span<const double> ranked, std::size_t k);
    std::string_view doc;    // its line in docs/language.md
};

std::span<const SelectionEntry> selections();
const SelectionEntry& entry(Selection s);
std::optional<Selection> selection_named(std::string_view name);
std::vector<std::string> selection_names();

}  // namespace ethos::kb
