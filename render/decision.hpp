// Renderers of a governor decision: plain text for people, JSON with the field names of the
// reference traces (traces/SCHEMA.md) for tools and golden comparisons.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/governor/governor.hpp"

namespace ethos::render {

std::string decision_text(const governor::Decision& d, const governor::Program& p);
// A value as JSON: enums by label, behaviours by name, records and lists as arrays.
nlohmann::ordered_json value_json(const graph::Value& v, const governor::Program& p);
nlohmann::ordered_json decision_json(const governor::Decision& d, const governor::Program& p);

}  // namespace ethos::render
