// A computed `table` as data (`ethos table --format csv|json`) and back (`--baseline`): CSV with
// a row per scenario and a column per character (`2`, `?` for no behaviour of the catalogue, `!`
// for a fault); JSON with every cell's behaviour (null when none matched), fault and timeline,
// which read_table_json reads again to compare a table with an earlier one.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "engine/scenario/table.hpp"
#include "ethos/result.hpp"

namespace ethos::render {

std::string table_csv(const scenario::TableReport& report);
nlohmann::ordered_json table_json(const scenario::TableReport& report);

// A table as table_json wrote it; an error names `source`, and the JSON path or the line and
// column of what is wrong.
Result<scenario::TableReport> read_table_json(std::string_view text, const std::string& source);

}  // namespace ethos::render
