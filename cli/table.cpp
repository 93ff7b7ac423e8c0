// `ethos table [FILE]`: runs every scenario of a `table` with every one of its characters and
// prints the behaviour id of each run, as the paper's Table 1; optionally draws every timeline.
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "cli/session.hpp"
#include "engine/scenario/table.hpp"
#include "render/run_svg.hpp"
#include "render/table_text.hpp"

namespace ethos::cli {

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
    const governor::Program& program = session->governor->program();
    bool drawn = true;   // false once a drawing could not be written (write_file said why)
    scenario::RunSink draw;
    if (!o.svg_dir.empty())
        draw = [&](const std::string& scenario, const std::string& character, const scenario::Trace& trace) {
            const std::string path = (std::filesystem::path(o.svg_dir) / fmt::format("{}-{}.svg", scenario, character)).string();
            return drawn = write_file(path, render::run_svg(trace, program), "--svg");
        };
    auto report = scenario::compute_table(session->run, program, *session->interpreter, *table, draw);
    if (!report) {
        if (drawn) fmt::print(stderr, "table {}: error: {}\n", session->run.tables[*table].name, report.error().message);
        return bad_input;
    }
    fmt::print("{}", render::table_text(report.value()));
    return ok;
}

}  // namespace ethos::cli
