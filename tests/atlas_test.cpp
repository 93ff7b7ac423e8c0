// The behaviour atlas (`ethos sweep`): the grid, the shards, painting from the explorer's leaves
// (and its cross-check: naive runs of every grid character give the same behaviours), the threads,
// the frames of the heat maps, and the exact text of the CSV, the SVG pieces, the summary and the
// progress line. The command's whole outputs and errors are goldens in tests/run (sweep_*.args).
#include <doctest/doctest.h>

#include <fmt/format.h>
#include <cmath>
#include <set>

#include "engine/analysis/atlas.hpp"
#include "engine/analysis/sweep.hpp"
#include "golden.hpp"
#include "render/atlas_csv.hpp"
#include "render/atlas_svg.hpp"
#include "render/atlas_text.hpp"
#include "support/loaded_run.hpp"
#include "support/xml_check.hpp"

namespace ethos::test {
namespace {

using analysis::Behaviour;
using analysis::Box;
using analysis::Grid;
using analysis::Span;
using K = Behaviour::Kind;

// Numeric traits by name, range and whether int (a TraitDesc has more fields: an enum trait's).
struct TraitSpec {
    const char* name;
    double lo, hi;
    bool integer;
};
std::vector<graph::TraitDesc> traits_of(std::initializer_list<TraitSpec> specs) {
    std::vector<graph::TraitDesc> out;
    for (const TraitSpec& s : specs) {
        graph::TraitDesc t;
        t.name = s.name;
        t.lo = s.lo;
        t.hi = s.hi;
        t.integer = s.integer;
        out.push_back(std::move(t));
    }
    return out;
}

const std::vector<graph::TraitDesc> three = traits_of({{"w", 0, 10, false}, {"a", 0, 10, false}, {"r", 0, 10, false}});
const std::vector<graph::TraitDesc> two = traits_of({{"x", 0, 10, false}, {"y", 0, 10, false}});

Grid grid_of(const std::vector<graph::TraitDesc>& traits, double step) {
    auto g = analysis::make_grid(traits, analysis::whole_space(traits), step);
    REQUIRE_MESSAGE(g, error_of(g));
    return g.value();
}

std::string grid_error(const std::vector<graph::TraitDesc>& traits, double step) {
    auto g = analysis::make_grid(traits, analysis::whole_space(traits), step);
    REQUIRE(!g);
    return g.error().message;
}

Box box(std::initializer_list<std::pair<double, double>> spans) {
    Box b;
    for (const auto& [lo, hi] : spans) b.traits.push_back({{lo, analysis::no_reason}, {hi, analysis::no_reason}});
    return b;
}

analysis::Leaf leaf(std::vector<Box> region, bool fault) {
    analysis::Leaf l;
    l.region = std::move(region);
    if (fault) l.trace.fault = scenario::RunFault{"boom", {}, false, 3};
    return l;
}

std::vector<Behaviour> paint_all(const Grid& g, const analysis::Exploration& ex, const catalogue::CatalogueInfo& catalogue,
                                 const std::vector<graph::TraitDesc>& traits) {
    const analysis::Painter painter(g, ex, catalogue, traits);
    std::vector<Behaviour> out(g.size());
    auto error = painter.paint({0, g.size()}, out);
    REQUIRE_MESSAGE(!error, (error ? error->message : std::string()));
    return out;
}

}  // namespace

TEST_CASE("atlas: grid values are lo + k*step up to hi, and hi is always the last") {
    const Grid g = grid_of(two, 0.1);
    REQUIRE(g.values[0].size() == 101);
    // 0 + 3 * 0.1 is 0.30000000000000004; the grid holds the decimal it stands for.
    CHECK(g.values[0][3] == 0.3);
    CHECK(fmt::format("{}", g.values[0][3]) == "0.3");
    CHECK(fmt::format("{}", g.values[0][7]) == "0.7");
    CHECK(g.values[0][100] == 10);
    CHECK(g.size() == 101 * 101);
    CHECK(grid_of(two, 2.5).values[1] == std::vector<double>{0, 2.5, 5, 7.5, 10});
    CHECK(grid_of(two, 3).values[0] == std::vector<double>{0, 3, 6, 9, 10});
    CHECK(grid_of(two, 20).values[0] == std::vector<double>{0, 10});
    // (0.3 - 0) / 0.1 is 2.9999999999999996: hi still ends the grid, once.
    const auto small = traits_of({{"s", 0, 0.3, false}});
    CHECK(grid_of(small, 0.1).values[0] == std::vector<double>{0, 0.1, 0.2, 0.3});
    const auto ints = traits_of({{"i", 0, 10, true}, {"n", 0, 1, false}});
    CHECK(grid_of(ints, 3).values[0] == std::vector<double>{0, 3, 6, 9, 10});
    // A fixed trait has its one value.
    Box space = analysis::whole_space(three);
    space.traits[1] = {{4, analysis::no_reason}, {4, analysis::no_reason}};
    auto fixed = analysis::make_grid(three, space, 2.5);
    REQUIRE(fixed);
    CHECK(fixed->values[1] == std::vector<double>{4});
    CHECK(fixed->size() == 25);
}

TEST_CASE("atlas: a step that is not above 0, does not fit an int trait, or makes too large a grid is refused") {
    for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL})
        CHECK(grid_error(two, bad) == "the step must be a number greater than 0");
    CHECK(grid_error(traits_of({{"n", 0, 1, false}, {"i", 0, 10, true}}), 0.5) ==
          "trait `i` is an int; the step must be a whole number");
    CHECK(grid_error(two, 1e-7) ==
          "the grid would have 100000001 values of `x`, more than 10000000; take a larger step");
    CHECK(grid_error(three, 1e-5) ==
          "the grid would have 1.000003000003e+18 characters, more than 1000000000000; take a larger step or fix some "
          "traits");
    // An int trait fixed at one value takes any step.
    const auto ints = traits_of({{"i", 0, 10, true}, {"n", 0, 1, false}});
    Box space = analysis::whole_space(ints);
    space.traits[0] = {{3, analysis::no_reason}, {3, analysis::no_reason}};
    CHECK(analysis::make_grid(ints, space, 0.5));
}

TEST_CASE("atlas: characters go in lexicographic order of the traits, the first slowest") {
    const Grid g = grid_of(three, 2.5);
    CHECK(g.coords(0) == std::vector<std::size_t>{0, 0, 0});
    CHECK(g.coords(1) == std::vector<std::size_t>{0, 0, 1});
    CHECK(g.coords(5) == std::vector<std::size_t>{0, 1, 0});
    CHECK(g.coords(25) == std::vector<std::size_t>{1, 0, 0});
    CHECK(g.coords(124) == std::vector<std::size_t>{4, 4, 4});
    CHECK(g.point(7) == std::vector<double>{0, 2.5, 5});
    for (std::size_t i = 0; i < g.size(); ++i) CHECK(g.index(g.coords(i)) == i);
}

TEST_CASE("atlas: shards are contiguous, in order, cover every character once and differ in size by one at most") {
    CHECK(analysis::shard(10, 1, 3).begin == 0);
    CHECK(analysis::shard(10, 1, 3).end == 4);
    CHECK(analysis::shard(10, 2, 3).begin == 4);
    CHECK(analysis::shard(10, 2, 3).end == 7);
    CHECK(analysis::shard(10, 3, 3).end == 10);
    CHECK(analysis::shard(2, 3, 3).size() == 0);
    for (std::size_t n = 1; n <= 9; ++n) {
        std::size_t at = 0, smallest = 125, largest = 0;
        for (std::size_t i = 1; i <= n; ++i) {
            const Span s = analysis::shard(125, i, n);
            CHECK(s.begin == at);
            at = s.end;
            smallest = std::min(smallest, s.size());
            largest = std::max(largest, s.size());
        }
        CHECK(at == 125);
        CHECK(largest - smallest <= 1);
    }
}

TEST_CASE("atlas: a slice value is found on the grid within a hair, and only there") {
    const Grid g = grid_of(two, 0.1);
    CHECK(analysis::grid_index(g, 0, 0.3) == 3u);
    CHECK(analysis::grid_index(g, 0, 0.30000000000000004) == 3u);
    CHECK(analysis::grid_index(g, 0, 10) == 100u);
    CHECK(analysis::grid_index(g, 0, 0) == 0u);
    CHECK(!analysis::grid_index(g, 0, 0.25));
    CHECK(!analysis::grid_index(g, 0, -0.1));
    CHECK(!analysis::grid_index(g, 0, 10.05));
}

TEST_CASE(
    "atlas: the painter gives every grid character its leaf's behaviour, and a trait the scenario pins takes its pin") {
    const catalogue::CatalogueInfo none;  // no entries: a run without a fault matches nothing
    const Grid g = grid_of(two, 2.5);
    analysis::Exploration ex;
    ex.space = analysis::whole_space(two);
    const double cut = analysis::next_up(4.75, false);
    ex.leaves.push_back(leaf({box({{0, 4.75}, {0, 10}})}, false));
    ex.leaves.push_back(leaf({box({{cut, 10}, {0, 5}}), box({{cut, 10}, {analysis::next_up(5, false), 10}})}, true));
    const std::vector<Behaviour> marks = paint_all(g, ex, none, two);
    for (std::size_t i = 0; i < g.size(); ++i) {
        CAPTURE(i);
        CHECK(marks[i].kind == (g.point(i)[0] <= 4.75 ? K::unmatched : K::fault));
    }

    analysis::Exploration pinned;
    pinned.space = analysis::whole_space(two);
    pinned.space.traits[1] = {{7, analysis::no_reason}, {7, analysis::no_reason}};
    pinned.leaves.push_back(leaf({box({{0, 5}, {7, 7}})}, true));
    pinned.leaves.push_back(leaf({box({{analysis::next_up(5, false), 10}, {7, 7}})}, false));
    const std::vector<Behaviour> at_pin = paint_all(g, pinned, none, two);
    for (std::size_t i = 0; i < g.size(); ++i) CHECK(at_pin[i].kind == (g.point(i)[0] <= 5 ? K::fault : K::unmatched));
}

TEST_CASE("atlas: a grid character in no leaf or in two is an error that names it") {
    const catalogue::CatalogueInfo none;
    const Grid g = grid_of(two, 2.5);
    std::vector<Behaviour> out(g.size());
    analysis::Exploration hole;
    hole.space = analysis::whole_space(two);
    hole.leaves.push_back(leaf({box({{0, 4}, {0, 10}})}, false));
    hole.leaves.push_back(leaf({box({{6, 10}, {0, 10}})}, false));
    auto error = analysis::Painter(g, hole, none, two).paint({0, g.size()}, out);
    REQUIRE(error);
    CHECK(error->message == "the character (x 5, y 0) lies in 0 of the exploration's leaves");

    analysis::Exploration overlap;
    overlap.space = analysis::whole_space(two);
    overlap.leaves.push_back(leaf({box({{0, 5}, {0, 10}})}, false));
    overlap.leaves.push_back(leaf({box({{5, 10}, {0, 10}})}, true));
    error = analysis::Painter(g, overlap, none, two).paint({12, g.size()}, std::span(out).subspan(12));
    REQUIRE(error);
    CHECK(error->message == "the character (x 5, y 5) lies in 2 of the exploration's leaves (0, 1)");

    // Two boxes of one leaf may meet: the leaf is still one.
    analysis::Exploration touching;
    touching.space = analysis::whole_space(two);
    touching.leaves.push_back(leaf({box({{0, 5}, {0, 10}}), box({{5, 10}, {0, 10}})}, false));
    CHECK(!analysis::Painter(g, touching, none, two).paint({0, g.size()}, out));
}

TEST_CASE(
    "atlas: fill gives the same behaviours whatever the workers and pieces, counts progress, and reports the earliest "
    "error") {
    const analysis::Filler mark = [](std::size_t s, Span part, std::span<Behaviour> out,
                                     unsigned) -> std::optional<Error> {
        for (std::size_t i = 0; i < part.size(); ++i)
            out[i] = {K::id, static_cast<std::int64_t>((part.begin + i) * 10 + s)};
        return std::nullopt;
    };
    std::vector<Behaviour> one, many;
    REQUIRE(!analysis::fill({5, 105}, 3, 1, 7, mark, one));
    REQUIRE(one.size() == 300);
    CHECK(one[0].id == 50);
    CHECK(one[100 + 99].id == 1041);
    for (unsigned workers : {2u, 3u, 8u}) {
        std::size_t last = 0;
        REQUIRE(!analysis::fill({5, 105}, 3, workers, 3, mark, many, [&](std::size_t done) { last = done; }));
        CHECK(many == one);
        CHECK(last == 300);
    }
    const analysis::Filler failing = [&](std::size_t s, Span part, std::span<Behaviour> out,
                                         unsigned w) -> std::optional<Error> {
        if (s == 1 && part.begin >= 6) return Error{fmt::format("piece at {}", part.begin)};
        return mark(s, part, out, w);
    };
    for (unsigned workers : {1u, 4u}) {
        auto error = analysis::fill({0, 20}, 2, workers, 3, failing, many);
        REQUIRE(error);
        CHECK(error->message == "piece at 6");
    }
}

TEST_CASE(
    "atlas: exact and naive sweeps agree on every character of a 2.5 grid, in all six cases and with a pinned trait") {
    for (const auto& file :
         {source_dir() / "scenarios" / "table1.scenario", source_dir() / "tests" / "run" / "sweep_pinned.scenario"}) {
        CAPTURE(file);
        auto loaded = load_run(file);
        REQUIRE_MESSAGE(loaded->problems.empty(), loaded->problems);
        const scenario::RunProgram& run = *loaded->run;
        const governor::Program& program = loaded->governor->program();
        scenario::Interpreter& interpreter = *loaded->interpreter;
        analysis::Explorer explorer(run, *loaded->governor, interpreter);
        const catalogue::CatalogueInfo& catalogue = run.catalogues.at(0).info;
        const Grid g = grid_of(program.traits, 2.5);
        std::vector<std::uint32_t> scenarios;
        for (std::uint32_t s = 0; s < run.scenarios.size(); ++s) scenarios.push_back(s);
        std::set<Behaviour> seen;
        for (std::uint32_t s : scenarios) {
            CAPTURE(run.scenarios[s].name);
            auto ex = explorer.explore(s, analysis::whole_space(program.traits));
            REQUIRE_MESSAGE(ex, error_of(ex));
            const std::vector<Behaviour> exact = paint_all(g, ex.value(), catalogue, program.traits);
            std::vector<Behaviour> naive(g.size());
            analysis::run_each(g, {0, g.size()}, s, interpreter, program, catalogue, naive);
            for (std::size_t i = 0; i < g.size(); ++i) {
                CAPTURE(g.point(i));
                CHECK(exact[i] == naive[i]);
            }
            seen.insert(exact.begin(), exact.end());
            if (run.scenarios[s].name == "pinned")  // wellbeing runs as 2 wherever the grid puts it
                for (std::size_t i = 0; i < g.size(); ++i) {
                    std::vector<std::size_t> c = g.coords(i);
                    c[0] = 0;
                    CHECK(exact[i] == exact[g.index(c)]);
                }
        }
        CHECK(seen.size() >= 4);  // the grid sees several behaviours, not one everywhere
    }
}

TEST_CASE("atlas: heat maps slice the last trait at its lowest, middle and highest value, over the first two others") {
    const Grid g = grid_of(three, 2.5);
    const auto slices = analysis::default_slices(g);
    REQUIRE(slices.size() == 3);
    CHECK(slices[0] == analysis::Slice{2u, 0});
    CHECK(slices[1] == analysis::Slice{2u, 2});
    CHECK(slices[2] == analysis::Slice{2u, 4});
    const analysis::Frame f = analysis::frame_of(g, slices[1]);
    CHECK(f.x == 0u);
    CHECK(f.y == 1u);
    CHECK(f.width == 5);
    CHECK(f.height == 5);
    const auto cells = analysis::frame_characters(g, f);
    REQUIRE(cells.size() == 25);
    CHECK(cells[0] == g.index({0, 0, 2}));
    CHECK(cells[1] == g.index({1, 0, 2}));
    CHECK(cells[5] == g.index({0, 1, 2}));
    // Slicing the first trait leaves the other two as axes.
    const analysis::Frame first = analysis::frame_of(g, {0u, 4});
    CHECK(first.x == 1u);
    CHECK(first.y == 2u);
    CHECK(analysis::frame_characters(g, first)[0] == g.index({4, 0, 0}));

    // A fixed trait is the slice: nothing is lost there, and the axes are the traits that vary.
    Box space = analysis::whole_space(three);
    space.traits[1] = {{9, analysis::no_reason}, {9, analysis::no_reason}};
    auto fixed = analysis::make_grid(three, space, 2.5);
    REQUIRE(fixed);
    const auto fixed_slices = analysis::default_slices(fixed.value());
    REQUIRE(fixed_slices.size() == 1);
    CHECK(fixed_slices[0] == analysis::Slice{1u, 0});
    const analysis::Frame across =
        analysis::frame_of(fixed.value(), {2u, 1});  // a slice along r: axes w, then the fixed a
    CHECK(across.x == 0u);
    CHECK(across.y == 1u);
    CHECK(across.height == 1);

    // Two traits: one map, no slice.
    const auto plain = analysis::default_slices(grid_of(two, 2.5));
    REQUIRE(plain.size() == 1);
    CHECK(!plain[0].trait);
    CHECK(analysis::frame_of(grid_of(two, 2.5), plain[0]).y == 1u);
}

TEST_CASE("atlas CSV: a header of traits then scenarios, rows in grid order, shortest exact numbers, ids, ? and !") {
    Box space = analysis::whole_space(traits_of({{"s", 0, 0.3, false}, {"t", 0, 10, false}}));
    space.traits[1] = {{5, analysis::no_reason}, {5, analysis::no_reason}};
    auto g = analysis::make_grid(traits_of({{"s", 0, 0.3, false}, {"t", 0, 10, false}}), space, 0.1);
    REQUIRE(g);
    CHECK(render::atlas_csv_header({"s", "t"}, {"case1", "odd,name"}) == "s,t,case1,\"odd,name\"\n");
    const std::vector<Behaviour> marks{{K::id, 2}, {K::id, 2},  {K::unmatched, 0}, {K::fault, 0},
                                       {K::id, 6}, {K::id, -1}, {K::id, 6},        {K::id, 6}};
    CHECK(render::atlas_csv_rows(g.value(), {0, 4}, 2, marks) == "0,5,2,6\n0.1,5,2,-1\n0.2,5,?,6\n0.3,5,!,6\n");
    // A span starts anywhere; the marks are the span's own.
    CHECK(render::atlas_csv_rows(g.value(), {2, 4}, 1, {{K::id, 3}, {K::id, 4}}) == "0.2,5,3\n0.3,5,4\n");
    const Grid fine = grid_of(two, 0.1);
    CHECK(render::atlas_csv_rows(fine, {3, 4}, 1, {{K::id, 1}}) == "0,0.3,1\n");
}

TEST_CASE("atlas SVG: ticks and file names read well, and a heat map is well-formed XML with its legend escaped") {
    CHECK(render::grid_text(0.30000000000000004, 0.1) == "0.3");
    CHECK(render::grid_text(5, 0.1) == "5");
    CHECK(render::grid_text(2.5, 2.5) == "2.5");
    CHECK(render::grid_text(0.05, 0.1) == "0.05");
    CHECK(render::grid_text(-0.0, 1) == "0");
    CHECK(render::grid_text(4.93, 0) == "4.93");
    const Grid g = grid_of(three, 0.1);
    CHECK(render::heat_map_file("case1", {"w", "a", "risk_propensity"}, g, {2u, 50}) == "case1-risk_propensity-5.svg");
    CHECK(render::heat_map_file("case1", {"w", "a", "r"}, g, {0u, 3}) == "case1-w-0.3.svg");
    CHECK(render::heat_map_file("case1", {"x", "y"}, grid_of(two, 1), {}) == "case1.svg");

    catalogue::CatalogueInfo catalogue;
    catalogue.entries.push_back({1, "asks <first> & \"waits\" 'here'", {}, {}});
    catalogue.entries.push_back({2, "never shown", {}, {}});
    const Grid small = grid_of(three, 5);
    render::HeatMap map{
        "door<1>", "a doc & more", "cat", &catalogue, {"w", "a", "r"}, &small, analysis::frame_of(small, {2u, 1}), {}};
    for (std::size_t i = 0; i < 9; ++i)
        map.cells.push_back(i < 3 ? Behaviour{K::id, 1} : i < 8 ? Behaviour{K::unmatched, 0} : Behaviour{K::fault, 0});
    const std::string svg = render::atlas_svg(map);
    CHECK_MESSAGE(xml_check(svg) == "", xml_check(svg));
    CHECK(svg.find("<title>door&lt;1&gt;: behaviours by w and a at r = 5</title>") != std::string::npos);
    CHECK(svg.find(">asks &lt;first&gt; &amp; &quot;waits&quot; &apos;here&apos;</text>") != std::string::npos);
    CHECK(svg.find(">the timeline matches no behaviour of the catalogue</text>") != std::string::npos);
    CHECK(svg.find(">the run stopped with a fault</text>") != std::string::npos);
    CHECK(svg.find("never shown") == std::string::npos);                         // the legend holds what the map shows
    CHECK(svg.find("<g fill=\"#4c72b0\"><title>1: asks") != std::string::npos);  // the first entry's colour
    // The lowest row (a = 0) is drawn at the bottom: three cells of behaviour 1 in one rectangle.
    CHECK(svg.find("<rect x=\"60\" y=\"180\" width=\"144\" height=\"48\"/>") != std::string::npos);
    CHECK(render::atlas_svg(map) == svg);
}

TEST_CASE("atlas text: the values of a trait's grid, and the progress line") {
    CHECK(render::grid_values_text({0, 2.5, 5, 7.5, 10}, 2.5) == "0 to 10 in steps of 2.5");
    CHECK(render::grid_values_text({0, 3, 6, 9, 10}, 3) == "0 to 9 in steps of 3, and 10");
    CHECK(render::grid_values_text({0, 10}, 20) == "0 and 10");
    CHECK(render::grid_values_text({4}, 0.1) == "fixed at 4");
    CHECK(render::progress_line(0, 100, 0) == "sweep [------------------------------]   0%  0 of 100");
    CHECK(render::progress_line(50, 100, 10) == "sweep [###############---------------]  50%  50 of 100, 10 s left");
    CHECK(render::progress_line(1, 1000, 1) == "sweep [------------------------------]   0%  1 of 1000, 17 min left");
    CHECK(render::progress_line(100, 100, 5) == "sweep [##############################] 100%  100 of 100");
}

TEST_CASE("atlas text: the summary counts characters by behaviour, names the shard and explains ? and !") {
    const Grid g = grid_of(two, 5);
    render::SweepSummary s{{"x", "y"},
                           &g,
                           {3, 6},
                           2,
                           3,
                           true,
                           6,
                           "cat",
                           {"one", "two"},
                           {{{{K::id, 2}, 2}, {{K::unmatched, 0}, 1}}, {{{K::fault, 0}, 3}}},
                           {}};
    CHECK(render::sweep_summary(s) ==
          "Swept characters 4 to 6 of 9 (shard 2/3) in 2 scenarios, naive: 6 scenario runs.\n"
          "  x  0 to 10 in steps of 5 (3 values)\n"
          "  y  0 to 10 in steps of 5 (3 values)\n"
          "\n"
          "Characters by behaviour (catalogue cat):\n"
          "scenario  2  ?  !\n"
          "one       2  1  0\n"
          "two       0  0  3\n"
          "  ?  the timeline matches no behaviour of the catalogue\n"
          "  !  the run stopped with a fault\n");
}

TEST_CASE("sweep: the CSV is byte-identical across runs and --jobs, and its shards in order are the whole of it") {
    const auto dir = source_dir() / "tests" / "run";
    const Run whole = run_ethos(dir, "sweep --step 0.5");
    REQUIRE(whole.exit_code == 0);
    CHECK(whole.output.size() > 9261 * 10);
    CHECK(run_ethos(dir, "sweep --step 0.5").output == whole.output);
    for (const char* jobs : {"2", "3"})
        CHECK(run_ethos(dir, std::string("sweep --step 0.5 --jobs ") + jobs).output == whole.output);
    for (int n : {1, 3, 7}) {
        std::string joined;
        for (int i = 1; i <= n; ++i) {
            const Run part = run_ethos(dir, fmt::format("sweep --step 0.5 --shard {}/{} --jobs 2", i, n));
            CHECK(part.exit_code == 0);
            joined += part.output;
        }
        CHECK(joined == whole.output);
    }
    // The naive sweep of a shard, on two threads, is the exact one.
    CHECK(run_ethos(dir, "sweep --step 0.5 --shard 40/97 --naive --jobs 2").output ==
          run_ethos(dir, "sweep --step 0.5 --shard 40/97").output);
}

TEST_CASE("sweep: the engine's sweep gives the same blocks, counts and heat-map cells on one thread and two, exact or naive") {
    auto loaded = load_run(source_dir() / "scenarios" / "table1.scenario");
    REQUIRE_MESSAGE(loaded->problems.empty(), loaded->problems);
    const scenario::RunProgram& run = *loaded->run;
    const governor::Program& program = loaded->governor->program();
    Runner second(*loaded->scenarios);
    analysis::Explorer explorer(run, *loaded->governor, *loaded->interpreter);
    const Grid g = grid_of(program.traits, 2.5);
    std::vector<std::uint32_t> scenarios;
    for (std::uint32_t s = 0; s < run.scenarios.size(); ++s) scenarios.push_back(s);
    std::vector<analysis::Exploration> explored;
    for (std::uint32_t s : scenarios) {
        auto ex = explorer.explore(s, analysis::whole_space(program.traits));
        REQUIRE_MESSAGE(ex, error_of(ex));
        explored.push_back(std::move(ex).value());
    }

    struct Swept {
        std::vector<Behaviour> blocks;   // every block's marks, in the order handed on
        analysis::SweepResult result;
        std::size_t last_progress = 0;
    };
    const auto sweep = [&](unsigned jobs, bool naive) {
        analysis::SweepOptions o;
        o.grid = &g;
        o.span = {3, g.size() - 2};
        o.run = &run;
        o.program = &program;
        o.catalogue = &run.catalogues.at(0).info;
        o.scenarios = scenarios;
        o.jobs = jobs;
        o.naive = naive;
        if (naive) o.interpreters = {loaded->interpreter, &detail::Access::data(second).interpreter};
        else
            for (const analysis::Exploration& ex : explored) o.explorations.push_back(&ex);
        o.maps = analysis::default_slices(g);
        o.block = 7;   // several blocks, and the last one short
        Swept out;
        auto r = analysis::sweep(
            o, [&](Span, const std::vector<Behaviour>& marks) { out.blocks.insert(out.blocks.end(), marks.begin(), marks.end()); },
            [&](std::size_t done) { out.last_progress = done; });
        REQUIRE_MESSAGE(r, error_of(r));
        out.result = std::move(r).value();
        return out;
    };
    const Swept one = sweep(1, false);
    const std::size_t characters = g.size() - 5;
    CHECK(one.blocks.size() == characters * scenarios.size());
    CHECK(one.last_progress == characters * scenarios.size());
    REQUIRE(one.result.counts.size() == scenarios.size());
    for (const auto& counts : one.result.counts) {
        std::size_t total = 0;
        for (const auto& [behaviour, n] : counts) total += n;
        CHECK(total == characters);
    }
    REQUIRE(one.result.maps.size() == 3);
    CHECK(one.result.maps[0].cells.size() == scenarios.size());
    for (const std::pair<unsigned, bool>& config : {std::pair{2u, false}, std::pair{1u, true}, std::pair{2u, true}}) {
        const unsigned jobs = config.first;   // not a structured binding: clang 14 cannot capture one
        const bool naive = config.second;
        CAPTURE(jobs);
        CAPTURE(naive);
        const Swept other = sweep(jobs, naive);
        CHECK(other.blocks == one.blocks);
        CHECK(other.result.counts == one.result.counts);
        CHECK(other.result.runs == (naive ? characters * scenarios.size() : one.result.runs));
        REQUIRE(other.result.maps.size() == one.result.maps.size());
        for (std::size_t m = 0; m < one.result.maps.size(); ++m) {
            CHECK(other.result.maps[m].characters == one.result.maps[m].characters);
            CHECK(other.result.maps[m].cells == one.result.maps[m].cells);
        }
    }
}

TEST_CASE("sweep: a naive sweep without interpreters, or an exact one without its explorations, is refused") {
    const Grid g = grid_of(two, 5);
    const scenario::RunProgram run;
    const governor::Program program;
    const catalogue::CatalogueInfo catalogue;
    analysis::SweepOptions o;
    o.grid = &g;
    o.span = {0, g.size()};
    o.run = &run;
    o.program = &program;
    o.catalogue = &catalogue;
    o.scenarios = {0};
    o.naive = true;
    auto naive = analysis::sweep(o);
    REQUIRE(!naive);
    CHECK(naive.error().message == "a naive sweep needs an interpreter for each thread");
    o.naive = false;
    auto exact = analysis::sweep(o);
    REQUIRE(!exact);
    CHECK(exact.error().message == "an exact sweep needs one exploration of each scenario");
}

}  // namespace ethos::test
