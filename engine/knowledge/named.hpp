// The knowledge base's registries (feature kinds, transforms, neighbour selections) are tables of
// entries, each with the `name` a policy writes: looked up by that name, and their names in the
// table's order, as messages list them. Written once here; each registry names its own table.
#pragma once

#include <optional>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace ethos::kb {

// The `key` of the entry called `name`, or none.
template <class Table, class Entry, class Key>
std::optional<Key> named(const Table& table, std::string_view name, Key Entry::*key) {
    for (const Entry& e : table)
        if (e.name == name) return e.*key;
    return std::nullopt;
}

template <class Table>
std::vector<std::string> names(const Table& table) {
    std::vector<std::string> out;
    out.reserve(std::size(table));
    for (const auto& e : table) out.emplace_back(e.name);
    return out;
}

}  // namespace ethos::kb
