// A `table` computed: one behaviour id (or none) per scenario and character, shared by
// `ethos table` and `ethos test`.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cli/session.hpp"
#include "engine/scenario/trace.hpp"

namespace ethos::cli {

struct TableReport {
    struct Cell {
        std::optional<std::int64_t> id;
        std::string timeline;
        std::string fault;
    };
    struct Row {
        std::string scenario, description;
        std::vector<Cell> cells;
    };
    std::string title, catalogue;
    std::vector<std::string> characters;
    std::vector<Row> rows;
    std::vector<std::pair<std::int64_t, std::string>> legend;
};

// Runs every cell; each run is handed to `on_run` (scenario, character, trace) when given, e.g. to
// draw it or compare it with a golden file. Null when a character cannot be set up (reported).
using RunSink = std::function<bool(const std::string& scenario, const std::string& character, const scenario::Trace& trace)>;
std::optional<TableReport> compute_table(Session& session, std::uint32_t table, const RunSink& on_run);

std::string table_text(const TableReport& report);

}  // namespace ethos::cli
