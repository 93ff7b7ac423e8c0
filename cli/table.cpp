// `ethos table [FILE]`: runs every scenario of a `table` with every one of its characters and
// prints the behaviour id of each run, as the paper's Table 1; optionally draws every timeline.
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "cli/session.hpp"
#include "cli/table.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/timeline.hpp"
#include "render/run_svg.hpp"

namespace ethos::cli {

namespace {

std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

}  // namespace

std::optional<TableReport> compute_table(Session& session, std::uint32_t table, const RunSink& on_run) {
    const graph::TableDesc& t = session.run.tables[table];
    const graph::CatalogueDesc& catalogue = session.run.catalogues[t.catalogue];
    const graph::GovernorProgram& program = session.governor->program();
    scenario::Interpreter& interpreter = *session.interpreter;
    TableReport out;
    out.title = t.doc.empty() ? t.name : t.doc;
    out.characters = t.characters;
    for (std::uint32_t s : t.scenarios) {
        TableReport::Row row;
        row.scenario = session.run.scenarios[s].name;
        row.description = session.run.scenarios[s].doc;
        for (const std::string& character : t.characters) {
            auto setup = interpreter.setup(s, character);
            if (!setup) {
                fmt::print(stderr, "table {}: error: {}\n", t.name, setup.error().message);
                return std::nullopt;
            }
            const scenario::Trace trace = interpreter.run(setup.value());
            TableReport::Cell cell;
            cell.id = catalogue::match_catalogue(catalogue.info, scenario::timeline_of(trace, program));
            cell.timeline = scenario::timeline_text(trace, program);
            if (trace.fault) cell.fault = trace.fault->message;
            if (on_run && !on_run(row.scenario, character, trace)) return std::nullopt;
            row.cells.push_back(std::move(cell));
        }
        out.rows.push_back(std::move(row));
    }
    for (const catalogue::CatalogueEntry& e : catalogue.info.entries) out.legend.emplace_back(e.id, e.doc);
    out.catalogue = catalogue.name;
    return out;
}

std::string table_text(const TableReport& r) {
    std::size_t name_w = 8, desc_w = 11;
    for (const TableReport::Row& row : r.rows) {
        name_w = std::max(name_w, row.scenario.size());
        desc_w = std::max(desc_w, row.description.size());
    }
    std::vector<std::size_t> widths;
    for (const std::string& c : r.characters) widths.push_back(std::max<std::size_t>(c.size(), 2));
    std::string out = r.title + "\n\n";
    std::string header = pad("scenario", name_w) + "  " + pad("description", desc_w);
    for (std::size_t i = 0; i < r.characters.size(); ++i) header += "  " + pad(r.characters[i], widths[i]);
    while (header.ends_with(' ')) header.pop_back();
    out += header + "\n";
    bool unmatched = false;
    for (const TableReport::Row& row : r.rows) {
        std::string line = pad(row.scenario, name_w) + "  " + pad(row.description, desc_w);
        for (std::size_t i = 0; i < row.cells.size(); ++i) {
            const TableReport::Cell& c = row.cells[i];
            std::string mark = c.id ? std::to_string(*c.id) : "?";
            if (!c.fault.empty()) mark = "!";
            unmatched |= !c.id || !c.fault.empty();
            line += "  " + pad(mark, widths[i]);
        }
        while (line.ends_with(' ')) line.pop_back();
        out += line + "\n";
    }
    out += fmt::format("\nBehaviours (catalogue {}):\n", r.catalogue);
    for (const auto& [id, doc] : r.legend) out += fmt::format("  {}  {}\n", id, doc);
    if (unmatched) {
        out += "  ?  the timeline matches no behaviour of the catalogue\n  !  the run stopped with a fault\n\nUnmatched runs:\n";
        for (const TableReport::Row& row : r.rows)
            for (std::size_t i = 0; i < row.cells.size(); ++i) {
                const TableReport::Cell& c = row.cells[i];
                if (c.id && c.fault.empty()) continue;
                out += fmt::format("  {} with {}: {}\n", row.scenario, r.characters[i],
                                   c.fault.empty() ? c.timeline : "stopped: " + c.fault);
            }
    }
    return out;
}

int run_table(const Common& common, const TableOptions& o) {
    int exit = ok;
    auto session = open_session(common, {o.file, o.policy, o.kb}, exit);
    if (!session) return exit;
    std::vector<std::string> names;
    std::optional<std::uint32_t> table;
    for (std::uint32_t i = 0; i < session->run.tables.size(); ++i) {
        names.push_back(session->run.tables[i].name);
        if (o.table.empty() ? !table : session->run.tables[i].name == o.table) table = i;
    }
    if (!table || (o.table.empty() && names.size() > 1)) {
        if (names.empty()) fmt::print(stderr, "{}: error: the program declares no table\n", o.file);
        else if (o.table.empty()) fmt::print(stderr, "{}: error: the program declares several tables ({}); choose one with --table\n", o.file, fmt::join(names, ", "));
        else fmt::print(stderr, "--table {}: error: no such table; the program has {}\n", o.table, fmt::join(names, ", "));
        return bad_input;
    }
    if (!o.svg_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.svg_dir, ec);
        if (ec || !std::filesystem::is_directory(o.svg_dir)) {
            fmt::print(stderr, "--svg {}: error: cannot create the folder\n", o.svg_dir);
            return bad_input;
        }
    }
    const graph::GovernorProgram& program = session->governor->program();
    RunSink draw;
    if (!o.svg_dir.empty())
        draw = [&](const std::string& scenario, const std::string& character, const scenario::Trace& trace) {
            const std::string path = (std::filesystem::path(o.svg_dir) / fmt::format("{}-{}.svg", scenario, character)).string();
            return write_file(path, render::run_svg(trace, program), "--svg");
        };
    auto report = compute_table(*session, *table, draw);
    if (!report) return bad_input;
    fmt::print("{}", table_text(*report));
    return ok;
}

}  // namespace ethos::cli
