// Renderers of a governor decision: plain text for people, JSON with the field names of the
// reference traces (traces/SCHEMA.md) for tools and golden comparisons.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/governor/governor.hpp"

namespace ethos::render {

std::string decision_text(const governor::Decision& d, const governor::Program& p);

// A flag of unfamiliar ground (kb::Unfamiliar) of candidate `c`, as a sentence: the feature, the
// value and what the partition's cases hold, or the nearest case's distance and the threshold.
std::string unfamiliar_text(const kb::Unfamiliar& u, const governor::CandidateReport& c, const governor::Program& p);
// Its kind as JSON names it: outside_range, unseen_value, far_case.
std::string_view unfamiliar_kind(kb::Unfamiliar::Kind kind);
// A value as JSON: enums by label, behaviours by name, records and lists as arrays.
nlohmann::ordered_json value_json(const graph::Value& v, const governor::Program& p);
nlohmann::ordered_json decision_json(const governor::Decision& d, const governor::Program& p);

}  // namespace ethos::render
