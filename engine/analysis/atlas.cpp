#include "engine/analysis/atlas.hpp"

#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <thread>

#include "engine/scenario/timeline.hpp"

namespace ethos::analysis {

std::size_t Grid::size() const {
    std::size_t n = 1;
    for (const auto& v : values) n *= v.size();
    return n;
}

std::vector<std::size_t> Grid::coords(std::size_t index) const {
    std::vector<std::size_t> c(values.size());
    for (std::size_t t = values.size(); t-- > 0;) {
        c[t] = index % values[t].size();
        index /= values[t].size();
    }
    return c;
}

std::size_t Grid::index(const std::vector<std::size_t>& coords) const {
    std::size_t i = 0;
    for (std::size_t t = 0; t < values.size(); ++t) i = i * values[t].size() + coords[t];
    return i;
}

std::vector<double> Grid::point(std::size_t index) const {
    const std::vector<std::size_t> c = coords(index);
    std::vector<double> p(values.size());
    for (std::size_t t = 0; t < values.size(); ++t) p[t] = values[t][c[t]];
    return p;
}

namespace {

// lo + k*step as the decimal a person would write: 0.3, not 0.30000000000000004 (the double
// nearest 12 significant digits, when that is within the tolerance).
double decimal(double x, double tolerance) {
    const double d = std::strtod(fmt::format("{:.12g}", x).c_str(), nullptr);
    return std::fabs(d - x) <= tolerance ? d : x;
}

}  // namespace

Result<Grid> make_grid(const std::vector<graph::TraitDesc>& traits, const Box& space, double step) {
    if (!std::isfinite(step) || !(step > 0)) return Error{"the step must be a number greater than 0"};
    Grid g;
    g.step = step;
    double total = 1;
    for (std::size_t t = 0; t < traits.size(); ++t) {
        const double lo = space.traits[t].lo.value, hi = space.traits[t].hi.value;
        std::vector<double> values{lo};
        if (lo < hi) {
            if (traits[t].integer && step != std::floor(step))
                return Error{fmt::format("trait `{}` is an int; the step must be a whole number", traits[t].name)};
            // A hair of tolerance so that rounding in (hi - lo) / step does not drop or double hi.
            const double tolerance = step * 1e-9;
            const double steps = std::floor((hi - lo + tolerance) / step);
            if (steps + 1 > max_grid_values)
                return Error{fmt::format("the grid would have {} values of `{}`, more than {}; take a larger step",
                                         steps + 1, traits[t].name, max_grid_values)};
            const auto k_max = static_cast<std::size_t>(steps);
            for (std::size_t k = 1; k <= k_max; ++k) values.push_back(decimal(lo + static_cast<double>(k) * step, tolerance));
            if (values.back() >= hi - tolerance)
                values.back() = hi;
            else
                values.push_back(hi);
        }
        total *= static_cast<double>(values.size());
        g.values.push_back(std::move(values));
    }
    if (total > max_grid_characters)
        return Error{
            fmt::format("the grid would have {} characters, more than {}; take a larger step or fix some traits", total,
                        max_grid_characters)};
    return g;
}

std::optional<std::size_t> grid_index(const Grid& grid, std::uint32_t trait, double x) {
    const std::vector<double>& v = grid.values[trait];
    const double hair = grid.step * 1e-6;
    auto it = std::lower_bound(v.begin(), v.end(), x - hair);
    if (it == v.end() || *it > x + hair) return std::nullopt;
    return static_cast<std::size_t>(it - v.begin());
}

Span shard(std::size_t size, std::size_t i, std::size_t n) {
    const std::size_t base = size / n, extra = size % n;
    const auto start = [&](std::size_t k) { return k * base + std::min(k, extra); };  // of part k (from 0)
    return {start(i - 1), start(i)};
}

Behaviour behaviour_of(const scenario::Trace& trace, const std::vector<catalogue::TimelineEntry>& timeline,
                       const catalogue::CatalogueInfo& catalogue) {
    if (trace.fault) return {Behaviour::Kind::fault, 0};
    if (auto id = catalogue::match_catalogue(catalogue, timeline)) return {Behaviour::Kind::id, *id};
    return {Behaviour::Kind::unmatched, 0};
}

Painter::Painter(const Grid& grid, const Exploration& ex, const catalogue::CatalogueInfo& catalogue,
                 const std::vector<graph::TraitDesc>& traits)
    : grid_(grid), traits_(traits) {
    std::vector<const Box*> boxes;
    for (std::uint32_t l = 0; l < ex.leaves.size(); ++l) {
        leaf_behaviour_.push_back(behaviour_of(ex.leaves[l].trace, ex.leaves[l].timeline, catalogue));
        for (const Box& b : ex.leaves[l].region) {
            boxes.push_back(&b);
            box_leaf_.push_back(l);
        }
    }
    words_ = std::max<std::size_t>(1, (boxes.size() + 63) / 64);
    masks_.resize(grid.values.size());
    for (std::size_t t = 0; t < grid.values.size(); ++t) {
        const Interval& span = ex.space.traits[t];
        for (double v : grid.values[t]) {
            const double x = std::clamp(v, span.lo.value, span.hi.value);  // a pinned trait takes its pin
            std::vector<std::uint64_t> mask(words_, 0);
            for (std::size_t b = 0; b < boxes.size(); ++b)
                if (boxes[b]->traits[t].contains(x)) mask[b / 64] |= std::uint64_t{1} << (b % 64);
            masks_[t].push_back(std::move(mask));
        }
    }
}

Error Painter::misplaced(std::size_t index) const {
    const std::vector<std::size_t> c = grid_.coords(index);
    std::vector<std::string> parts;
    std::vector<std::uint32_t> leaves;
    std::vector<std::uint64_t> in(words_, ~std::uint64_t{0});
    for (std::size_t t = 0; t < c.size(); ++t) {
        parts.push_back(fmt::format("{} {}", traits_[t].name, grid_.values[t][c[t]]));
        for (std::size_t w = 0; w < words_; ++w) in[w] &= masks_[t][c[t]][w];
    }
    for (std::size_t b = 0; b < box_leaf_.size(); ++b)
        if ((in[b / 64] >> (b % 64) & 1) && std::find(leaves.begin(), leaves.end(), box_leaf_[b]) == leaves.end())
            leaves.push_back(box_leaf_[b]);
    return Error{fmt::format("the character ({}) lies in {} of the exploration's leaves{}", fmt::join(parts, ", "),
                             leaves.size(), leaves.empty() ? "" : fmt::format(" ({})", fmt::join(leaves, ", ")))};
}

std::optional<Error> Painter::paint(Span span, std::span<Behaviour> out) const {
    if (span.size() == 0) return std::nullopt;
    const std::size_t traits = grid_.values.size();
    std::vector<std::size_t> c = grid_.coords(span.begin);
    // prefix[t]: the boxes holding the character's first t traits; an odometer over the span only
    // recomputes the traits that changed.
    std::vector<std::vector<std::uint64_t>> prefix(traits + 1, std::vector<std::uint64_t>(words_, ~std::uint64_t{0}));
    std::size_t valid = 0;  // prefix[0..valid] are up to date
    for (std::size_t i = 0; i < span.size(); ++i) {
        for (std::size_t t = valid; t < traits; ++t)
            for (std::size_t w = 0; w < words_; ++w) prefix[t + 1][w] = prefix[t][w] & masks_[t][c[t]][w];
        // Boxes of one leaf may touch, never those of two: the leaf must be unique.
        std::optional<std::uint32_t> leaf;
        bool several = false;
        for (std::size_t w = 0; w < words_; ++w)
            for (std::uint64_t bits = prefix[traits][w]; bits; bits &= bits - 1) {
                const std::uint32_t l = box_leaf_[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))];
                several |= leaf && *leaf != l;
                if (!leaf) leaf = l;
            }
        if (!leaf || several) return misplaced(span.begin + i);
        out[i] = leaf_behaviour_[*leaf];
        // The next character: the last trait moves fastest.
        std::size_t t = traits;
        while (t-- > 0) {
            if (++c[t] < grid_.values[t].size()) break;
            c[t] = 0;
        }
        valid = t < traits ? t : 0;
    }
    return std::nullopt;
}

void run_each(const Grid& grid, Span span, std::uint32_t scenario, scenario::Interpreter& interpreter,
              const governor::Program& program, const catalogue::CatalogueInfo& catalogue, std::span<Behaviour> out) {
    for (std::size_t i = 0; i < span.size(); ++i) {
        const scenario::Trace trace =
            interpreter.run(interpreter.setup_for(scenario, grid.point(span.begin + i), "custom"));
        out[i] = behaviour_of(trace, scenario::timeline_of(trace, program), catalogue);
    }
}

std::optional<Error> fill(Span span, std::size_t scenarios, unsigned workers, std::size_t piece, const Filler& filler,
                          std::vector<Behaviour>& out, const Progress& progress) {
    const std::size_t n = span.size();
    out.assign(n * scenarios, Behaviour{});
    piece = std::max<std::size_t>(piece, 1);
    const std::size_t pieces = (n + piece - 1) / piece, jobs = pieces * scenarios;
    std::atomic<std::size_t> next{0};
    std::mutex lock;
    std::size_t done = 0;
    std::optional<std::pair<std::size_t, Error>> failed;  // the earliest job's error
    const auto work = [&](unsigned worker) {
        for (std::size_t j = next++; j < jobs; j = next++) {
            const std::size_t s = j / pieces, p = j % pieces;
            const Span part{span.begin + p * piece, std::min(span.end, span.begin + (p + 1) * piece)};
            auto error = filler(s, part, std::span<Behaviour>(out).subspan(s * n + p * piece, part.size()), worker);
            const std::lock_guard<std::mutex> guard(lock);
            if (error) {
                if (!failed || j < failed->first) failed.emplace(j, std::move(*error));
                continue;
            }
            done += part.size();
            if (progress) progress(done);
        }
    };
    workers = static_cast<unsigned>(std::clamp<std::size_t>(workers, 1, std::max<std::size_t>(jobs, 1)));
    if (workers == 1) {
        work(0);
    } else {
        std::vector<std::jthread> threads;
        for (unsigned w = 0; w < workers; ++w) threads.emplace_back(work, w);
    }
    if (failed) return std::move(failed->second);
    return std::nullopt;
}

std::vector<Slice> default_slices(const Grid& grid) {
    const std::size_t traits = grid.values.size();
    if (traits < 3) return {Slice{}};
    for (std::size_t t = traits; t-- > 0;)
        if (grid.values[t].size() == 1) return {Slice{static_cast<std::uint32_t>(t), 0}};
    const auto last = static_cast<std::uint32_t>(traits - 1);
    const std::size_t n = grid.values[last].size();
    return {Slice{last, 0}, Slice{last, (n - 1) / 2}, Slice{last, n - 1}};
}

Frame frame_of(const Grid& grid, const Slice& slice) {
    Frame f;
    f.slice = slice;
    f.held.assign(grid.values.size(), 0);
    std::vector<std::uint32_t> axes;
    for (int pass = 0; pass < 2; ++pass)
        for (std::uint32_t t = 0; t < grid.values.size(); ++t)
            if (t != slice.trait && (grid.values[t].size() > 1) == (pass == 0)) axes.push_back(t);
    if (!axes.empty()) f.x = axes[0];
    if (axes.size() > 1) f.y = axes[1];
    if (slice.trait) f.held[*slice.trait] = slice.index;
    if (f.x) f.width = grid.values[*f.x].size();
    if (f.y) f.height = grid.values[*f.y].size();
    return f;
}

std::vector<std::size_t> frame_characters(const Grid& grid, const Frame& f) {
    std::vector<std::size_t> out;
    out.reserve(f.width * f.height);
    std::vector<std::size_t> c = f.held;
    for (std::size_t y = 0; y < f.height; ++y)
        for (std::size_t x = 0; x < f.width; ++x) {
            if (f.x) c[*f.x] = x;
            if (f.y) c[*f.y] = y;
            out.push_back(grid.index(c));
        }
    return out;
}

}  // namespace ethos::analysis
