// "Did you mean" hints: the nearest of the known names to a misspelt one.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ethos {

// Damerau-Levenshtein distance (adjacent transpositions count one).
std::size_t edit_distance(const std::string& a, const std::string& b);

// "did you mean `x`?" for the candidate nearest to `name` (ties: the first in byte order), or ""
// when none is within a third of the name's length (at least one edit).
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

// `kind` and the name as a message gives it: "input `hour`", or "input with an empty name" for
// "", which a pair of backticks would hide.
inline std::string named(std::string_view kind, std::string_view name) {
    std::string out(kind);
    if (name.empty()) return out + " with an empty name";
    out += " `";
    out += name;
    return out + "`";
}

}  // namespace ethos
