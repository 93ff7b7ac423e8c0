#include "engine/scenario/table.hpp"

#include <algorithm>

#include "engine/scenario/timeline.hpp"

namespace ethos::scenario {

Result<TableReport> compute_table(const scenario::RunProgram& run, const governor::Program& program,
                                  Interpreter& interpreter, std::uint32_t table, const RunSink& on_run, const TableRuns& runs) {
    const scenario::TableDesc& t = run.tables[table];
    const scenario::CatalogueDesc& catalogue = run.catalogues[t.catalogue];
    TableReport out;
    out.title = t.doc.empty() ? t.name : t.doc;
    out.characters = runs.characters.empty() ? t.characters : runs.characters;
    if (!t.scenarios.empty()) out.policy = run.scenarios[t.scenarios.front()].policy;
    for (std::uint32_t s : t.scenarios) {
        TableReport::Row row;
        row.scenario = run.scenarios[s].name;
        row.description = run.scenarios[s].doc;
        for (const std::string& character : out.characters) {
            auto setup = interpreter.setup(s, character);
            if (!setup) return setup.error();
            if (runs.adjust)
                if (auto adjusted = runs.adjust(setup.value()); !adjusted) return adjusted.error();
            const Trace trace = interpreter.run(setup.value());
            TableReport::Cell cell;
            cell.id = catalogue::match_catalogue(catalogue.info, timeline_of(trace, program));
            cell.timeline = timeline_text(trace, program);
            if (trace.fault) cell.fault = trace.fault->message;
            if (on_run && !on_run(row.scenario, character, trace)) return Error{"stopped by the caller"};
            row.cells.push_back(std::move(cell));
        }
        out.rows.push_back(std::move(row));
    }
    for (const catalogue::CatalogueEntry& e : catalogue.info.entries) out.legend.emplace_back(e.id, e.doc);
    out.catalogue = catalogue.name;
    return out;
}

std::vector<CellChange> changed_cells(const TableReport& before, const TableReport& now) {
    std::vector<CellChange> out;
    for (const TableReport::Row& row : now.rows)
        for (const TableReport::Row& old : before.rows) {
            if (old.scenario != row.scenario) continue;
            for (std::size_t c = 0; c < now.characters.size() && c < row.cells.size(); ++c)
                for (std::size_t o = 0; o < before.characters.size() && o < old.cells.size(); ++o)
                    if (before.characters[o] == now.characters[c] && old.cells[o].id != row.cells[c].id)
                        out.push_back({row.scenario, now.characters[c], old.cells[o].id, row.cells[c].id});
        }
    return out;
}

TableChanges compare_tables(const TableReport& before, const TableReport& now) {
    TableChanges out;
    auto only = [](const std::vector<std::string>& in, const std::vector<std::string>& other) {
        std::vector<std::string> found;
        for (const std::string& x : in)
            if (std::find(other.begin(), other.end(), x) == other.end()) found.push_back(x);
        return found;
    };
    out.added_characters = only(now.characters, before.characters);
    out.removed_characters = only(before.characters, now.characters);
    std::vector<std::string> rows_before, rows_now;
    for (const TableReport::Row& r : before.rows) rows_before.push_back(r.scenario);
    for (const TableReport::Row& r : now.rows) rows_now.push_back(r.scenario);
    out.added_scenarios = only(rows_now, rows_before);
    out.removed_scenarios = only(rows_before, rows_now);
    out.cells = changed_cells(before, now);
    // A baseline written before tables named their policy names none: nothing to compare.
    if (!before.policy.empty() && before.policy != now.policy) out.policy = std::pair{before.policy, now.policy};
    return out;
}

}  // namespace ethos::scenario
