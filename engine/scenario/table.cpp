#include "engine/scenario/table.hpp"

#include "engine/scenario/timeline.hpp"

namespace ethos::scenario {

Result<TableReport> compute_table(const scenario::RunProgram& run, const governor::Program& program,
                                  Interpreter& interpreter, std::uint32_t table, const RunSink& on_run) {
    const scenario::TableDesc& t = run.tables[table];
    const scenario::CatalogueDesc& catalogue = run.catalogues[t.catalogue];
    TableReport out;
    out.title = t.doc.empty() ? t.name : t.doc;
    out.characters = t.characters;
    for (std::uint32_t s : t.scenarios) {
        TableReport::Row row;
        row.scenario = run.scenarios[s].name;
        row.description = run.scenarios[s].doc;
        for (const std::string& character : t.characters) {
            auto setup = interpreter.setup(s, character);
            if (!setup) return setup.error();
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

}  // namespace ethos::scenario
