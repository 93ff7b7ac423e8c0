#include "engine/analysis/sweep.hpp"

#include <algorithm>
#include <deque>

#include "engine/governor/governor.hpp"
#include "engine/scenario/interpreter.hpp"

namespace ethos::analysis {

namespace {

// Neighbours mostly agree: counts runs of equal behaviours, not each one.
void count_runs(std::span<const Behaviour> marks, std::map<Behaviour, std::size_t>& counts) {
    if (marks.empty()) return;
    const Behaviour* run_of = &marks[0];
    std::size_t length = 0;
    for (const Behaviour& b : marks) {
        if (!(b == *run_of)) {
            counts[*run_of] += length;
            run_of = &b;
            length = 0;
        }
        ++length;
    }
    counts[*run_of] += length;
}

std::vector<HeatMapCells> empty_maps(const SweepOptions& o) {
    std::vector<HeatMapCells> maps;
    for (const Slice& slice : o.maps) {
        HeatMapCells m{frame_of(*o.grid, slice), {}, {}};
        m.characters = frame_characters(*o.grid, m.frame);
        m.cells.assign(o.scenarios.size(), std::vector<Behaviour>(m.characters.size()));
        maps.push_back(std::move(m));
    }
    return maps;
}

void keep_cells(Span part, std::size_t scenarios, const std::vector<Behaviour>& marks, std::vector<HeatMapCells>& maps) {
    for (HeatMapCells& m : maps)
        for (std::size_t c = 0; c < m.characters.size(); ++c)
            if (m.characters[c] >= part.begin && m.characters[c] < part.end)
                for (std::size_t s = 0; s < scenarios; ++s)
                    m.cells[s][c] = marks[s * part.size() + (m.characters[c] - part.begin)];
}

// A naive sweep's interpreters beyond the caller's, each on a governor workspace of its own. Kept
// in deques, which never move what they hold: each interpreter points at its workspace.
struct ExtraWorkers {
    std::deque<governor::Workspace> workspaces;
    std::deque<scenario::Interpreter> interpreters;
};

// The caller's interpreters, then (given the governor) new ones until there is one per job.
std::vector<scenario::Interpreter*> naive_interpreters(const SweepOptions& o, unsigned jobs, ExtraWorkers& extra) {
    std::vector<scenario::Interpreter*> out = o.interpreters;
    if (o.governor)
        while (out.size() < jobs) {
            governor::Workspace& workspace = extra.workspaces.emplace_back(*o.governor);
            out.push_back(&extra.interpreters.emplace_back(*o.run, workspace));
        }
    return out;
}

}  // namespace

Result<SweepResult> sweep(const SweepOptions& o, const BlockSink& on_block, const Progress& progress) {
    const bool naive = o.naive;
    const std::size_t scenarios = o.scenarios.size();
    // A thread per interpreter at most: each runs on its own.
    unsigned jobs = std::max(o.jobs, 1u);
    ExtraWorkers extra;
    std::vector<scenario::Interpreter*> interpreters;
    if (naive) {
        if (o.interpreters.empty()) return Error{"a naive sweep needs an interpreter for each thread"};
        interpreters = naive_interpreters(o, jobs, extra);
        jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, interpreters.size()));
    } else if (o.explorations.size() != scenarios) {
        return Error{"an exact sweep needs one exploration of each scenario"};
    }
    SweepResult out;
    // Exact: the painters share the explorations, read-only. Naive: one interpreter per thread.
    std::vector<Painter> painters;
    if (naive) {
        out.runs = o.span.size() * scenarios;
    } else {
        for (const Exploration* ex : o.explorations) {
            out.runs += ex->runs;
            painters.emplace_back(*o.grid, *ex, *o.catalogue, o.program->traits);
        }
    }
    const Filler filler = [&](std::size_t s, Span part, std::span<Behaviour> marks, unsigned worker) -> std::optional<Error> {
        if (naive) {
            run_each(*o.grid, part, o.scenarios[s], *interpreters[worker], *o.program, *o.catalogue, marks);
            return std::nullopt;
        }
        if (auto error = painters[s].paint(part, marks)) return Error{o.run->scenarios[o.scenarios[s]].name + ": " + error->message};
        return std::nullopt;
    };

    out.counts.resize(scenarios);
    out.maps = empty_maps(o);
    std::vector<Behaviour> marks;
    const std::size_t block = std::max<std::size_t>(o.block, 1);
    for (std::size_t from = o.span.begin; from < o.span.end; from += block) {
        const Span part{from, std::min(o.span.end, from + block)};
        const std::size_t before = (from - o.span.begin) * scenarios;
        Progress block_progress;
        if (progress) block_progress = [&](std::size_t done) { progress(before + done); };
        if (auto error = fill(part, scenarios, jobs, naive ? 4 : 4096, filler, marks, block_progress)) return std::move(*error);
        for (std::size_t s = 0; s < scenarios; ++s)
            count_runs(std::span<const Behaviour>(marks).subspan(s * part.size(), part.size()), out.counts[s]);
        keep_cells(part, scenarios, marks, out.maps);
        if (on_block) on_block(part, marks);
    }
    return out;
}

}  // namespace ethos::analysis
