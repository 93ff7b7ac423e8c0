// The behaviour atlas as CSV: a header naming the traits, then the scenarios, and one row per grid
// character in grid order with its trait values (shortest exact form) and its behaviour in each
// scenario (`2`, `?` for no catalogue entry, `!` for a fault). Rows come a span at a time, so that
// a sweep writes as it goes and `cat` of the shards, in order, is the whole CSV.
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/atlas.hpp"

namespace ethos::render {

// `2`, `?` or `!`.
std::string behaviour_text(const analysis::Behaviour& b);

// A text as one CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);

std::string atlas_csv_header(const std::vector<std::string>& traits, const std::vector<std::string>& scenarios);

// The rows of the characters `span`; `marks` as analysis::fill gives them, scenario by scenario.
std::string atlas_csv_rows(const analysis::Grid& grid, analysis::Span span, std::size_t scenarios,
                           const std::vector<analysis::Behaviour>& marks);

}  // namespace ethos::render
