// "Did you mean" hints: the nearest of the known names to a misspelt one.
#pragma once

#include <string>
#include <vector>

namespace ethos {

// Damerau-Levenshtein distance (adjacent transpositions count one).
std::size_t edit_distance(const std::string& a, const std::string& b);

// "did you mean `x`?" for the candidate nearest to `name` (ties: the first in byte order), or ""
// when none is within a third of the name's length (at least one edit).
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace ethos
