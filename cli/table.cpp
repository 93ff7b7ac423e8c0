// `ethos table [FILE]`: runs every scenario of a `table` with every one of its characters and
// prints the behaviour id of each run, as the paper's Table 1; optionally draws every timeline.
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "cli/diff.hpp"
#include "cli/report.hpp"
#include "cli/session.hpp"
#include "engine/scenario/table.hpp"
#include "render/run_svg.hpp"
#include "grammar/read_file.hpp"
#include "engine/scenario/settings.hpp"
#include "render/table_data.hpp"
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
        if (names.empty()) report_error(common, code::nothing, o.file, "the program declares no table");
        else if (o.table.empty()) report_error(common, code::nothing, o.file, fmt::format("the program declares several tables ({}); choose one with --table", fmt::join(names, ", ")));
        else report_error(common, code::no_such, fmt::format("--table {}", o.table), fmt::format("no such table; the program has {}", fmt::join(names, ", ")));
        return bad_input;
    }
    if (!o.svg_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.svg_dir, ec);
        if (ec || !std::filesystem::is_directory(o.svg_dir)) {
            report_error(common, code::file, fmt::format("--svg {}", o.svg_dir), "cannot create the folder");
            return bad_input;
        }
    }
    const governor::Program& program = session->governor->program();
    bool drawn = true;   // false once a drawing could not be written (write_file said why)
    scenario::RunSink draw;
    if (!o.svg_dir.empty())
        draw = [&](const std::string& scenario, const std::string& character, const scenario::Trace& trace) {
            const std::string path = (std::filesystem::path(o.svg_dir) / fmt::format("{}-{}.svg", scenario, character)).string();
            return drawn = write_file(common, path, render::run_svg(trace, program), "--svg");
        };
    // Read first: a bad baseline is found before the runs, not after.
    std::optional<scenario::TableReport> baseline;
    if (!o.baseline.empty()) {
        auto text = read_file(o.baseline, 64u << 20);
        auto read = text ? render::read_table_json(text.value(), o.baseline) : Result<scenario::TableReport>(text.error());
        if (!read) {
            report_error(common, code::baseline, "--baseline", read.error().message);
            return bad_input;
        }
        baseline = std::move(read).value();
    }
    scenario::TableRuns runs;
    runs.characters = o.characters;
    if (!o.sets.empty())
        runs.adjust = [&](scenario::Setup& setup) -> Result<bool> {
            for (const std::string& assignment : o.sets)
                if (auto applied = scenario::apply_set(session->run, program, setup, assignment); !applied)
                    return Error{fmt::format("--set {}: {}", assignment, applied.error().message)};
            return true;
        };
    auto report = scenario::compute_table(session->run, program, *session->interpreter, *table, draw, runs);
    if (!report) {
        if (drawn) report_error(common, code::run, fmt::format("table {}", session->run.tables[*table].name), report.error().message);
        return bad_input;
    }
    if (o.format == "json") fmt::print("{}\n", render::table_json(report.value()).dump(2));
    else if (o.format == "csv") fmt::print("{}", render::table_csv(report.value()));
    else fmt::print("{}", render::table_text(report.value()));
    if (!baseline) return ok;
    const scenario::TableChanges changes = scenario::compare_tables(*baseline, report.value());
    // On stderr: stdout stays the table, in its format (written out first, so that the order of
    // the two is the same wherever they go).
    std::fflush(stdout);
    fmt::print(stderr, "{}", table_changes_text(changes, o.baseline));
    return changes.empty() ? ok : failed;
}

}  // namespace ethos::cli
