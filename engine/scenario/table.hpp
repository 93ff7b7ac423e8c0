// A `table` computed: every scenario of the table run with every one of its characters, and the
// behaviour of the catalogue each run shows (the paper's Table 1). `ethos table` prints it and
// `ethos test` compares it with its golden file (render/table_text.hpp writes it).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/scenario/program.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/trace.hpp"
#include "ethos/result.hpp"

namespace ethos::scenario {

struct TableReport {
    struct Cell {
        std::optional<std::int64_t> id;    // the catalogue entry matched; none: no entry matches
        std::string timeline;
        std::string fault;                 // empty: the run ended without one
    };
    struct Row {
        std::string scenario, description;
        std::vector<Cell> cells;           // aligned with `characters`
    };
    std::string title, catalogue;
    std::string policy;                    // the policy file its runs ran with (ScenarioDesc::policy)
    std::vector<std::string> characters;
    std::vector<Row> rows;
    std::vector<std::pair<std::int64_t, std::string>> legend;   // the catalogue's ids and docs
};

// Each run, as it ends (scenario, character, trace), e.g. to draw it or compare it with a golden
// file; false stops the table.
using RunSink = std::function<bool(const std::string& scenario, const std::string& character, const Trace& trace)>;

// What a caller may change in a table's runs (`ethos table --characters`, `--set`): other
// characters of the policy than the table's, and a change to every run's setup after its
// character is set, which may refuse with its message.
struct TableRuns {
    std::vector<std::string> characters;             // empty: the table's own
    std::function<Result<bool>(Setup&)> adjust;
};

// Runs every cell of `run.tables[table]` on `interpreter`, in order: scenario by scenario, each with
// the characters in order. Fails when a character cannot be set up (the interpreter's message), when
// `runs.adjust` refuses, or when `on_run` stops it ("stopped by the caller").
Result<TableReport> compute_table(const scenario::RunProgram& run, const governor::Program& program,
                                  Interpreter& interpreter, std::uint32_t table, const RunSink& on_run = {},
                                  const TableRuns& runs = {});

// The cells of `now` whose behaviour differs from `before`'s (by scenario and character; cells of
// only one of them are not compared), in `now`'s order.
struct CellChange {
    std::string scenario, character;
    std::optional<std::int64_t> before, now;   // none: no behaviour of the catalogue matched
};
std::vector<CellChange> changed_cells(const TableReport& before, const TableReport& now);

// Everything that differs between two tables: the columns (characters) and rows (scenarios) of
// only one of them, in the order of the table that has them, and the cells of both that changed;
// and the policy, when the two name different ones.
struct TableChanges {
    std::vector<std::string> added_characters, removed_characters;
    std::vector<std::string> added_scenarios, removed_scenarios;
    std::vector<CellChange> cells;
    std::optional<std::pair<std::string, std::string>> policy;   // before, now
    bool empty() const {
        return added_characters.empty() && removed_characters.empty() && added_scenarios.empty() && removed_scenarios.empty() &&
               cells.empty() && !policy;
    }
};
TableChanges compare_tables(const TableReport& before, const TableReport& now);

}  // namespace ethos::scenario
