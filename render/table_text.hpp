// A computed `table` (engine/scenario/table.hpp) as text: the paper's Table 1, one behaviour id
// per scenario and character, the catalogue's legend, and the runs that match no behaviour.
#pragma once

#include <string>

#include "engine/scenario/table.hpp"

namespace ethos::render {

std::string table_text(const scenario::TableReport& report);

}  // namespace ethos::render
