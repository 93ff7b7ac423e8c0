// Fuzz target (differential): the behaviour atlas of `ethos sweep`, exact against naive. The exact
// way explores a scenario once over a box of character space (engine/analysis/explorer.hpp) and
// paints every character of a grid from the leaves (analysis::Painter); the naive way (`ethos sweep
// --naive`, analysis::run_each) runs the scenario for each character. The two must give the same
// behaviour — catalogue id, `?` or `!` — for every character of the grid.
//
// The session is scenarios/table1.scenario with its policy (policies/facility.policy), opened as
// the command line opens it (cli/session.hpp), once. From the bytes a FuzzedDataProvider picks:
//   - in one input of four, a case base of its own: policies/cases/medication.csv with rows
//     dropped or their acceptability flipped (written into the scratch folder, given as `--kb`
//     would be); a case base that does not load is a pass;
//   - the scenario, among the program's;
//   - the grid's step (from a list of steps that divide [0, 10] evenly or not, or any in [1.5, 12])
//     and traits fixed as `--fix TRAIT=V` fixes them (at a bound, the middle, one decimal, or any
//     value in range); while the grid has more than 64 characters another trait is fixed, so that
//     the naive runs stay fast.
// An exploration that stops at its cell limit is a pass; painting that fails (a character in no
// leaf or in several) is a finding, as is any difference.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/session.hpp"
#include "common.hpp"
#include "engine/analysis/atlas.hpp"
#include "engine/analysis/explorer.hpp"

namespace {

using namespace ethos;

constexpr std::size_t max_characters = 64;

std::unique_ptr<cli::Session> open(const std::string& kb) {
    cli::Common common;
    int exit = 0;
    return cli::open_session(common, {(fuzz::source_dir() / "scenarios" / "table1.scenario").string(), "", kb}, exit);
}

const std::unique_ptr<cli::Session>& shipped() {
    static const std::unique_ptr<cli::Session> s = [] {
        auto session = open("");
        if (!session) fuzz::finding("scenarios/table1.scenario does not open");
        return session;
    }();
    return s;
}

// The lines of the shipped case base: its header, then its rows.
const std::vector<std::string>& case_lines() {
    static const std::vector<std::string> lines = [] {
        std::ifstream in(fuzz::source_dir() / "policies" / "cases" / "medication.csv", std::ios::binary);
        std::vector<std::string> out;
        for (std::string line; std::getline(in, line);)
            if (!line.empty()) out.push_back(line);
        if (out.size() < 2) fuzz::finding("policies/cases/medication.csv has no rows");
        return out;
    }();
    return lines;
}

// A row with its acceptability (the last field but one) flipped.
std::string flipped(const std::string& row) {
    const std::size_t last = row.rfind(',');
    const std::size_t label = last == std::string::npos || last == 0 ? std::string::npos : row.rfind(',', last - 1);
    if (label == std::string::npos || last - label != 2) return row;
    std::string out = row;
    out[label + 1] = out[label + 1] == '1' ? '0' : '1';
    return out;
}

const scenario::CatalogueDesc* catalogue_of(const scenario::RunProgram& run) {
    if (run.catalogues.size() == 1) return &run.catalogues[0];
    if (run.tables.size() == 1) return &run.catalogues[run.tables[0].catalogue];
    return nullptr;
}

std::string describe(const analysis::Behaviour& b) {
    switch (b.kind) {
        case analysis::Behaviour::Kind::id: return std::to_string(b.id);
        case analysis::Behaviour::Kind::unmatched: return "?";
        case analysis::Behaviour::Kind::fault: return "!";
    }
    return "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    std::unique_ptr<cli::Session> own;
    cli::Session* session = shipped().get();
    std::string setup;
    if (in.ConsumeIntegralInRange(0, 3) == 0) {
        const std::vector<std::string>& lines = case_lines();
        std::string csv = lines[0] + "\n";
        for (std::size_t i = 1; i < lines.size(); ++i) switch (in.ConsumeIntegralInRange(0, 3)) {
                case 1: csv += flipped(lines[i]) + "\n"; setup += fmt::format("flip row {}; ", i); break;
                case 2: setup += fmt::format("drop row {}; ", i); break;
                default: csv += lines[i] + "\n";
            }
        const auto file = fuzz::scratch_dir("sweep") / "cases.csv";
        fuzz::write_bytes(file, csv);
        own = open(file.string());
        if (!own) return 0;
        session = own.get();
        setup += "own case base; ";
    }
    const scenario::RunProgram& run = session->run;
    const governor::Program& program = session->governor->program();
    const scenario::CatalogueDesc* catalogue = catalogue_of(run);
    if (!catalogue || run.scenarios.empty()) fuzz::finding("table1.scenario has no catalogue or no scenario");
    const std::uint32_t scenario = in.ConsumeIntegralInRange<std::uint32_t>(0, static_cast<std::uint32_t>(run.scenarios.size() - 1));

    static constexpr double steps[] = {10, 5, 2.5, 2, 4, 3, 3.3, 7, 1.25, 2.2, 6, 9.99, 0.7, 1};
    const double step = in.ConsumeBool() ? steps[in.ConsumeIntegralInRange<std::size_t>(0, std::size(steps) - 1)]
                                         : in.ConsumeFloatingPointInRange(1.5, 12.0);
    analysis::Box space = analysis::whole_space(program.traits);
    std::vector<bool> fixed(program.traits.size(), false);
    auto fix = [&](std::size_t t) {
        const graph::TraitDesc& d = program.traits[t];
        double v = 0;
        switch (in.ConsumeIntegralInRange(0, 4)) {
            case 0: v = d.lo; break;
            case 1: v = d.hi; break;
            case 2: v = (d.lo + d.hi) / 2; break;
            case 3: v = std::round(in.ConsumeFloatingPointInRange(d.lo, d.hi) * 10) / 10; break;
            default: v = in.ConsumeFloatingPointInRange(d.lo, d.hi);
        }
        if (d.integer) v = std::round(v);
        v = std::clamp(v, d.lo, d.hi);
        space.traits[t] = {{v + 0.0, analysis::no_reason}, {v + 0.0, analysis::no_reason}};
        fixed[t] = true;
        setup += fmt::format("--fix {}={}; ", d.name, v);
    };
    for (std::size_t t = 0; t < program.traits.size(); ++t)
        if (in.ConsumeIntegralInRange(0, 2) == 0) fix(t);
    Result<analysis::Grid> grid = analysis::make_grid(program.traits, space, step);
    for (std::size_t t = 0; grid && grid->size() > max_characters && t < program.traits.size(); ++t)
        if (!fixed[t]) {
            fix(t);
            grid = analysis::make_grid(program.traits, space, step);
        }
    if (!grid || grid->size() > max_characters) return 0;
    setup += fmt::format("--step {} --scenario {}", step, run.scenarios[scenario].name);

    analysis::Explorer explorer(run, *session->governor, *session->interpreter);
    if (auto shape = explorer.shape_error()) fuzz::finding("the shipped policy is not of the shape the explorer needs", shape->message);
    auto exploration = explorer.explore(scenario, space);
    if (!exploration) return 0;
    const catalogue::CatalogueInfo& info = catalogue->info;
    const analysis::Painter painter(grid.value(), exploration.value(), info, program.traits);
    const analysis::Span all{0, grid->size()};
    std::vector<analysis::Behaviour> exact(all.size()), naive(all.size());
    if (auto error = painter.paint(all, exact)) fuzz::finding("the leaves do not partition the grid", setup + "\n" + error->message);
    analysis::run_each(grid.value(), all, scenario, *session->interpreter, program, info, naive);
    for (std::size_t i = 0; i < all.size(); ++i)
        if (!(exact[i] == naive[i])) {
            std::ostringstream point;
            for (double v : grid->point(i)) point << v << ' ';
            fuzz::finding("the exact sweep and the naive one differ",
                          fmt::format("{}\ncharacter {} ({}): exact {}, naive {}", setup, i, point.str(), describe(exact[i]),
                                      describe(naive[i])));
        }
    return 0;
}
