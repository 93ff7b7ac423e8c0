// `ethos sweep [FILE] --step S`: the behaviour atlas. For every character of a grid over character
// space, the behaviour it shows in each scenario, as CSV and as heat maps. Exact by default: each
// scenario is explored once and the grid painted from the leaves; `--naive` runs every character.
// The sweep itself (threads and their interpreters, blocks, counts) is the engine's
// (engine/analysis/sweep.hpp); here are its flags, its files and what it prints. The CSV is
// written block by block, as the sweep goes.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/analysis.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/analysis/sweep.hpp"
#include "grammar/write_file.hpp"
#include "render/atlas_csv.hpp"
#include "render/atlas_svg.hpp"
#include "render/atlas_text.hpp"

namespace ethos::cli {

namespace {

constexpr unsigned max_jobs = 256;

std::optional<std::uint64_t> whole(const std::string& s) {
    std::uint64_t x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
    return x;
}

std::optional<double> number(const std::string& s) {
    double x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
    return x;
}

std::string trait_names(const governor::Program& p) {
    std::vector<std::string> names;
    for (const graph::TraitDesc& t : p.traits) names.push_back(t.name);
    return fmt::format("{}", fmt::join(names, ", "));
}

// `--slice TRAIT=VALUE`: a value on the trait's grid.
std::optional<analysis::Slice> parse_slice(const Analysis& a, const analysis::Grid& grid, const std::string& text) {
    const std::string flag = "--slice " + text;
    const auto eq = text.find('=');
    if (eq == std::string::npos) {
        report_error(a.common, code::bad_value, flag, "expected TRAIT=VALUE");
        return std::nullopt;
    }
    const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
    const governor::Program& p = a.program();
    std::uint32_t t = 0;
    while (t < p.traits.size() && p.traits[t].name != name) ++t;
    if (t == p.traits.size()) {
        report_error(a.common, code::no_such, flag, fmt::format("the policy has no trait `{}`; it has {}", name, trait_names(p)));
        return std::nullopt;
    }
    const auto x = number(value);
    if (!x) {
        report_error(a.common, code::bad_value, flag, fmt::format("expected a number for trait `{}`, found `{}`", name, value));
        return std::nullopt;
    }
    const auto index = analysis::grid_index(grid, t, *x);
    if (!index) {
        const std::vector<double>& v = grid.values[t];
        report_error(a.common, code::no_such, flag, fmt::format("{} is not on the grid of `{}`: {}", value, name, render::grid_values_text(v, grid.step)));
        return std::nullopt;
    }
    return analysis::Slice{t, *index};
}

// The scenarios of `--scenario` (each once), else those of the tables, else all.
std::optional<std::vector<std::uint32_t>> chosen_scenarios(const Analysis& a, const std::vector<std::string>& names) {
    const scenario::RunProgram& run = a.session->run;
    std::vector<std::uint32_t> scenarios;
    const auto add = [&](std::uint32_t s) {
        if (std::find(scenarios.begin(), scenarios.end(), s) == scenarios.end()) scenarios.push_back(s);
    };
    for (const std::string& name : names) {
        const auto s = scenario_named(a, name, "--scenario " + name);
        if (!s) return std::nullopt;
        add(*s);
    }
    if (names.empty()) {
        for (const scenario::TableDesc& t : run.tables)
            for (std::uint32_t s : t.scenarios) add(s);
        if (run.tables.empty())
            for (std::uint32_t s = 0; s < run.scenarios.size(); ++s) add(s);
    }
    return scenarios;
}

// One heat map per scenario and map into `dir`; how many, or nothing when one cannot be written.
std::optional<std::size_t> write_heat_maps(const Analysis& a, const analysis::Grid& grid, const std::vector<std::uint32_t>& scenarios,
                                           const std::vector<analysis::HeatMapCells>& maps, const std::string& dir) {
    const scenario::RunProgram& run = a.session->run;
    std::vector<std::string> traits;
    for (const graph::TraitDesc& t : a.program().traits) traits.push_back(t.name);
    std::size_t files = 0;
    for (std::size_t s = 0; s < scenarios.size(); ++s)
        for (const analysis::HeatMapCells& m : maps) {
            const scenario::ScenarioDesc& scenario = run.scenarios[scenarios[s]];
            const render::HeatMap view{scenario.name, scenario.doc, a.catalogue->name, &a.catalogue->info, traits, &grid, m.frame, m.cells[s]};
            const std::string name = render::heat_map_file(scenario.name, traits, grid, m.frame.slice);
            if (!write_file(a.common, (std::filesystem::path(dir) / name).string(), render::atlas_svg(view), "--svg")) return std::nullopt;
            ++files;
        }
    return files;
}

// A progress line on stderr, only on a terminal and only once the sweep has run for a second.
class ProgressBar {
public:
    explicit ProgressBar(std::size_t total) : total_(total), on_(isatty(STDERR_FILENO) == 1), start_(Clock::now()) {}
    ~ProgressBar() {
        if (drawn_) fmt::print(stderr, "\r\033[K");
    }
    void update(std::size_t done) {
        if (!on_) return;
        const auto now = Clock::now();
        if (now - start_ < std::chrono::seconds(1) || (drawn_ && now - last_ < std::chrono::milliseconds(100))) return;
        last_ = now;
        drawn_ = true;
        const double seconds = std::chrono::duration<double>(now - start_).count();
        fmt::print(stderr, "\r{}\033[K", render::progress_line(done, total_, seconds));
        std::fflush(stderr);
    }

private:
    using Clock = std::chrono::steady_clock;
    std::size_t total_;
    bool on_;
    bool drawn_ = false;
    Clock::time_point start_, last_;
};

// The flags that need no program: a typo should not wait for a load.
struct Numbers {
    double step = 0;
    unsigned jobs = 1;
    std::uint64_t shard = 1, shards = 1;
};

std::optional<Numbers> parse_numbers(const Common& common, const SweepOptions& o) {
    if (o.step.empty()) {
        report_error(common, code::usage, "ethos sweep", "give the grid's step with --step S, e.g. --step 0.1");
        return std::nullopt;
    }
    Numbers out;
    const auto step = number(o.step);
    if (!step || !(*step > 0)) {
        report_error(common, code::bad_value, fmt::format("--step {}", o.step), "expected a number greater than 0");
        return std::nullopt;
    }
    out.step = *step;
    const auto jobs = whole(o.jobs);
    if (!jobs || *jobs < 1 || *jobs > max_jobs) {
        report_error(common, code::bad_value, fmt::format("--jobs {}", o.jobs), fmt::format("expected a number of threads from 1 to {}", max_jobs));
        return std::nullopt;
    }
    out.jobs = static_cast<unsigned>(*jobs);
    if (!o.shard.empty()) {
        const auto slash = o.shard.find('/');
        const auto i = slash == std::string::npos ? std::nullopt : whole(o.shard.substr(0, slash));
        const auto n = slash == std::string::npos ? std::nullopt : whole(o.shard.substr(slash + 1));
        if (!i || !n || *i < 1 || *i > *n) {
            report_error(common, code::bad_value, fmt::format("--shard {}", o.shard), "expected i/n with 1 <= i <= n, e.g. --shard 2/4");
            return std::nullopt;
        }
        out.shard = *i;
        out.shards = *n;
    }
    return out;
}

// Each `--slice` once, in order; the default slices without any.
std::optional<std::vector<analysis::Slice>> parse_slices(const Analysis& a, const analysis::Grid& grid,
                                                         const std::vector<std::string>& texts) {
    std::vector<analysis::Slice> slices;
    for (const std::string& text : texts) {
        const auto slice = parse_slice(a, grid, text);
        if (!slice) return std::nullopt;
        if (std::find(slices.begin(), slices.end(), *slice) == slices.end()) slices.push_back(*slice);
    }
    if (slices.empty()) slices = analysis::default_slices(grid);
    return slices;
}

// The part of the grid to sweep; nothing when the shard cannot be had, or a heat map needs more.
std::optional<analysis::Span> span_of(const Common& common, const analysis::Grid& grid, const Numbers& n, const SweepOptions& o) {
    if (n.shards > grid.size()) {   // some shards would be empty: an exit 0 with nothing in it misleads
        report_error(common, code::bad_value, fmt::format("--shard {}", o.shard), fmt::format("the grid has {} characters; it cannot be cut into {} parts", grid.size(), n.shards));
        return std::nullopt;
    }
    const analysis::Span span = analysis::shard(grid.size(), n.shard, n.shards);
    if (!o.svg_dir.empty() && span.size() != grid.size()) {
        report_error(common, code::bad_value, fmt::format("--svg {}", o.svg_dir), "a heat map needs the whole grid; sweep without --shard to draw them");
        return std::nullopt;
    }
    return span;
}

// The outputs are opened before the sweep, which can be long; the folder first, as the CSV may go
// into it. False, said on stderr, when one cannot be.
bool open_outputs(const Common& common, const SweepOptions& o, std::optional<OutputFile>& csv_file) {
    if (!o.svg_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.svg_dir, ec);
        if (!std::filesystem::is_directory(o.svg_dir, ec)) {
            report_error(common, code::file, fmt::format("--svg {}", o.svg_dir), "cannot create the folder");
            return false;
        }
    }
    if (!o.csv.empty()) {
        auto opened = OutputFile::open(o.csv);
        if (!opened) {
            report_error(common, code::file, fmt::format("--csv {}", o.csv), "cannot write the file: " + opened.error().message);
            return false;
        }
        csv_file.emplace(std::move(opened).value());
    }
    return true;
}

// Exact: one exploration per scenario, looked up. Naive: the session's interpreter, and the engine
// makes one more per extra thread over the session's governor.
std::optional<analysis::SweepOptions> engine_options(Analysis& a, const analysis::Grid& grid, analysis::Span span,
                                                     const std::vector<std::uint32_t>& scenarios, unsigned jobs, bool naive) {
    analysis::SweepOptions sweep;
    sweep.grid = &grid;
    sweep.span = span;
    sweep.run = &a.session->run;
    sweep.program = &a.program();
    sweep.catalogue = &a.catalogue->info;
    sweep.scenarios = scenarios;
    sweep.jobs = jobs;
    sweep.naive = naive;
    if (!naive) {
        for (std::uint32_t s : scenarios) {
            const analysis::Exploration* ex = a.exploration(s);
            if (!ex) return std::nullopt;
            sweep.explorations.push_back(ex);
        }
    } else {
        sweep.interpreters.push_back(a.session->interpreter);
        sweep.governor = &a.session->governor->governor();
    }
    return sweep;
}

}  // namespace

int run_sweep(const Common& common, const SweepOptions& o) {
    const auto numbers = parse_numbers(common, o);
    if (!numbers) return bad_input;
    int exit = ok;
    auto a = open_analysis(common, o.analysis, exit);
    if (!a) return exit;
    auto made = analysis::make_grid(a->program().traits, a->space, numbers->step);
    if (!made) {
        report_error(common, code::bad_value, fmt::format("--step {}", o.step), made.error().message);
        return bad_input;
    }
    const analysis::Grid grid = std::move(made).value();
    const auto chosen = chosen_scenarios(*a, o.scenarios);
    if (!chosen) return bad_input;
    const std::vector<std::uint32_t>& scenarios = *chosen;
    const auto slices = parse_slices(*a, grid, o.slices);
    if (!slices) return bad_input;
    if (!a->catalogue) {
        fmt::print(
            stderr,
            "{}: error: the program declares no catalogue of behaviours (or several: choose one with --catalogue)\n",
            o.analysis.file);
        return bad_input;
    }
    const auto span = span_of(common, grid, *numbers, o);
    std::optional<OutputFile> csv_file;
    if (!span || !open_outputs(common, o, csv_file)) return bad_input;
    const bool csv_to_stdout = o.csv.empty() && o.svg_dir.empty();
    const auto emit = [&](const std::string& text) {
        if (csv_to_stdout)
            std::fwrite(text.data(), 1, text.size(), stdout);
        else if (!o.csv.empty())
            (void)csv_file->write(text);   // a failure is kept, and said when the file is closed
    };
    std::vector<std::string> trait_names_list, scenario_names;
    for (const graph::TraitDesc& t : a->program().traits) trait_names_list.push_back(t.name);
    for (std::uint32_t s : scenarios) scenario_names.push_back(a->session->run.scenarios[s].name);

    auto sweep = engine_options(*a, grid, *span, scenarios, numbers->jobs, o.naive);
    if (!sweep) return bad_input;
    if (!o.svg_dir.empty()) sweep->maps = *slices;
    if (numbers->shard == 1) emit(render::atlas_csv_header(trait_names_list, scenario_names));
    ProgressBar bar(span->size() * scenarios.size());
    auto swept = analysis::sweep(
        *sweep, [&](analysis::Span part, const std::vector<analysis::Behaviour>& marks) { emit(render::atlas_csv_rows(grid, part, scenarios.size(), marks)); },
        [&](std::size_t done) { bar.update(done); });
    if (!swept) {
        fmt::print(stderr, "ethos sweep: internal error: {}\n", swept.error().message);
        return internal;
    }

    std::vector<std::string> wrote;
    if (!o.csv.empty()) {
        if (Status closed = csv_file->close(); !closed) {
            report_error(common, code::file, fmt::format("--csv {}", o.csv), "cannot write the file: " + closed.error().message);
            return bad_input;
        }
        wrote.push_back(o.csv);
    }
    if (!o.svg_dir.empty()) {
        const auto files = write_heat_maps(*a, grid, scenarios, swept->maps, o.svg_dir);
        if (!files) return bad_input;
        wrote.push_back(fmt::format("{} heat map{} into {}", *files, *files == 1 ? "" : "s", o.svg_dir));
    }
    if (csv_to_stdout) return ok;
    render::SweepSummary summary{trait_names_list, &grid,       *span, numbers->shard, numbers->shards, o.naive, swept->runs,
                                 a->catalogue->name, scenario_names, swept->counts, wrote};
    fmt::print("{}", render::sweep_summary(summary));
    return ok;
}

}  // namespace ethos::cli
