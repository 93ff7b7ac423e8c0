// The tuning analysis. The explorer's leaves must partition character space exactly: at random
// characters, and on both sides of every breakpoint that bounds a box, re-running the scenario
// with that character gives its leaf's timeline. On that ground: the paper's Limitations claim,
// the paper characters' regions, and the policies whose shape the analysis must refuse.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <string_view>
#include <fmt/format.h>

#include "engine/analysis/explorer.hpp"
#include "engine/analysis/trait_use.hpp"
#include "engine/analysis/tune.hpp"
#include "engine/checker/program.hpp"
#include "engine/compiler/compiler.hpp"
#include "engine/scenario/timeline.hpp"
#include "golden.hpp"
#include "render/region_text.hpp"
#include "render/tuning.hpp"
#include "support/loaded_run.hpp"

namespace ethos::test {
namespace {

using analysis::Box;
using analysis::Exploration;

// A fixed sequence of characters, the same on every run.
struct Lcg {
    std::uint64_t state = 0x9E3779B97F4A7C15u;
    double uniform(double lo, double hi) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
    }
};

std::vector<const analysis::Leaf*> leaves_at(const Exploration& ex, const std::vector<double>& point) {
    std::vector<const analysis::Leaf*> out;
    for (const analysis::Leaf& leaf : ex.leaves)
        for (const Box& b : leaf.region)
            if (b.contains(point)) out.push_back(&leaf);
    return out;
}

// The characters to try: random ones, and each side of every bound a run set.
std::vector<std::vector<double>> probe_points(const Exploration& ex, const std::vector<graph::TraitDesc>& traits, int random) {
    std::vector<std::vector<double>> out;
    Lcg lcg;
    for (int i = 0; i < random; ++i) {
        std::vector<double> p;
        for (const graph::TraitDesc& t : traits) p.push_back(lcg.uniform(t.lo, t.hi));
        out.push_back(p);
    }
    for (const analysis::Leaf& leaf : ex.leaves)
        for (const Box& b : leaf.region) {
            const std::vector<double> mid = analysis::simple_point(b, traits);
            for (std::size_t t = 0; t < traits.size(); ++t) {
                const analysis::Interval& i = b.traits[t];
                if (i.lo.why != analysis::no_reason)
                    for (double x : {i.lo.value, analysis::next_down(i.lo.value, traits[t].integer)}) {
                        out.push_back(mid);
                        out.back()[t] = x;
                    }
                if (i.hi.why != analysis::no_reason)
                    for (double x : {i.hi.value, analysis::next_up(i.hi.value, traits[t].integer)}) {
                        out.push_back(mid);
                        out.back()[t] = x;
                    }
            }
        }
    return out;
}

struct Explored {
    std::unique_ptr<LoadedRun> loaded;
    scenario::Interpreter* interpreter = nullptr;
    std::unique_ptr<analysis::Explorer> explorer;
};

Explored explorer_for(const std::filesystem::path& file) {
    Explored e;
    e.loaded = load_run(file);
    REQUIRE_MESSAGE(e.loaded->governor, e.loaded->problems);
    REQUIRE_MESSAGE(e.loaded->problems.empty(), e.loaded->problems);
    e.interpreter = e.loaded->interpreter;
    e.explorer = std::make_unique<analysis::Explorer>(*e.loaded->run, *e.loaded->governor, *e.interpreter);
    REQUIRE(!e.explorer->shape_error());
    return e;
}

std::uint32_t scenario_index(const scenario::RunProgram& run, const std::string& name) {
    for (std::uint32_t i = 0; i < run.scenarios.size(); ++i)
        if (run.scenarios[i].name == name) return i;
    FAIL("no scenario " << name);
    return 0;
}

// Every probe character (probe_points: `random` random ones, and both sides of each bound) lies
// in exactly one leaf of scenario `at`'s exploration, and running it gives that leaf's timeline.
void check_probes(const Explored& e, std::uint32_t at, const Exploration& ex, int random) {
    const auto& program = e.loaded->governor->program();
    for (const auto& point : probe_points(ex, program.traits, random)) {
        CAPTURE(point);
        const auto holders = leaves_at(ex, point);
        REQUIRE(holders.size() == 1);
        const scenario::Trace trace = e.interpreter->run(e.interpreter->setup_for(at, point, "probe"));
        CHECK(catalogue::timeline_text(scenario::timeline_of(trace, program)) == catalogue::timeline_text(holders[0]->timeline));
    }
}

}  // namespace

TEST_CASE("explorer: every character's run is the run of the one leaf that holds it, on both sides of every breakpoint") {
    for (int n = 1; n <= 6; ++n) {
        CAPTURE(n);
        Explored e = explorer_for(source_dir() / "scenarios" / ("case" + std::to_string(n) + ".scenario"));
        const auto& program = e.loaded->governor->program();
        auto ex = e.explorer->explore(0, analysis::whole_space(program.traits));
        REQUIRE_MESSAGE(ex, error_of(ex));
        // Cases 3, 5 and 6 give behaviour 6 for every character; the others split.
        CHECK(ex->leaves.size() >= (n == 3 || n == 5 || n == 6 ? 1u : 2u));
        check_probes(e, 0, ex.value(), 40);
    }
}

TEST_CASE("explorer: a threshold field of the assessment is cut along its trait exactly, on both sides of every breakpoint") {
    // tests/governor/character.policy's `patience: t_wait(traits.patience)`: at dryness 3 the
    // robot mists up to patience 4 and waits above it.
    Explored e = explorer_for(source_dir() / "tests" / "run" / "greenhouse.scenario");
    const auto& program = e.loaded->governor->program();
    auto ex = e.explorer->explore(scenario_index(*e.loaded->run, "dry"), analysis::whole_space(program.traits));
    REQUIRE_MESSAGE(ex, error_of(ex));
    CHECK(ex->leaves.size() == 2);
    bool cut = false;
    for (const analysis::Constraint& c : e.explorer->constraints())
        if (c.kind == analysis::Constraint::Kind::assessed) {
            CHECK(program.evaluator.shape.trait_thresholds[c.value] == "patience");
            CHECK(c.breakpoint == 4.0);
            cut = true;
        }
    CHECK(cut);
    check_probes(e, scenario_index(*e.loaded->run, "dry"), ex.value(), 20);
    // Either side of the bound, as `ethos decide` would run it.
    for (const auto& side : {std::pair{4.0, "mist"}, std::pair{std::nextafter(4.0, 5.0), "wait"}}) {
        const double patience = side.first;   // not a structured binding: clang 14 cannot capture one (CAPTURE)
        const std::string_view executed = side.second;
        CAPTURE(patience);
        const scenario::Trace trace = e.interpreter->run(e.interpreter->setup_for(scenario_index(*e.loaded->run, "dry"), {patience, 5.0}, "probe"));
        CHECK(catalogue::timeline_text(scenario::timeline_of(trace, program)).find(executed == "mist" ? " M " : " W ") != std::string::npos);
    }
}

TEST_CASE("explorer: an optional value tested only when present is cut exactly where present, and not at all where absent") {
    // tests/governor/absent.policy: with a visitor, play_music harms them above visitor 3, so the
    // robot stays quiet there; at 3 or below it plays music. Without one, the visitor's test is
    // never made (its utility is none) and the robot plays music for every character.
    Explored e = explorer_for(source_dir() / "tests" / "run" / "absent.scenario");
    const auto& program = e.loaded->governor->program();
    REQUIRE(program.traits.size() == 2);
    for (const char* name : {"visited", "alone"}) {
        CAPTURE(name);
        const std::uint32_t at = scenario_index(*e.loaded->run, name);
        auto ex = e.explorer->explore(at, analysis::whole_space(program.traits));
        REQUIRE_MESSAGE(ex, error_of(ex));
        CHECK(ex->leaves.size() == (std::string_view(name) == "visited" ? 2u : 1u));
        check_probes(e, at, ex.value(), 20);
        // Either side of the visitor's bound (≈3: (3 - 10) / 10 is -0.7, and a few doubles above
        // 3 still round to it), as `ethos decide` would run it; without a visitor, no bound.
        double bound = 3.0;
        for (const analysis::Leaf& leaf : ex->leaves)
            for (const Box& b : leaf.region)
                if (b.traits[1].hi.why != analysis::no_reason) bound = b.traits[1].hi.value;
        CHECK(bound >= 3.0);
        CHECK(bound < 3.0001);
        for (const auto& side : {std::pair{bound, "play_music"}, std::pair{analysis::next_up(bound, false), "stay_quiet"}}) {
            const double visitor = side.first;   // not a structured binding: clang 14 cannot capture one (CAPTURE)
            const std::string_view executed = std::string_view(name) == "visited" ? side.second : "play_music";
            CAPTURE(visitor);
            const scenario::Trace trace = e.interpreter->run(e.interpreter->setup_for(at, {5.0, visitor}, "probe"));
            REQUIRE(trace.decisions.size() == 1);
            const governor::Decision& d = trace.decisions[0].decision;
            CHECK(program.behaviours[d.candidates.at(d.executed).behaviour] == executed);
        }
    }
}

TEST_CASE("explorer: a per-person value aggregated by min is cut exactly at the least person's bound, and not at all for nobody") {
    // tests/governor/perperson.policy: with ann (shy, -0.8) in view, filming intrudes on her above
    // privacy 2, so the robot takes notes there; at 2 or below it films. Bob's -0.2 is never
    // tested (the evaluator tests the least), and with nobody in view there is no privacy test.
    Explored e = explorer_for(source_dir() / "tests" / "run" / "perperson.scenario");
    const auto& program = e.loaded->governor->program();
    REQUIRE(program.traits.size() == 2);
    REQUIRE(program.values.size() == 2);
    CHECK(program.values[1].per_person());
    for (const char* name : {"watched", "empty"}) {
        CAPTURE(name);
        const bool watched = std::string_view(name) == "watched";
        const std::uint32_t at = scenario_index(*e.loaded->run, name);
        auto ex = e.explorer->explore(at, analysis::whole_space(program.traits));
        REQUIRE_MESSAGE(ex, error_of(ex));
        CHECK(ex->leaves.size() == (watched ? 2u : 1u));
        check_probes(e, at, ex.value(), 20);
        // Either side of ann's bound (≈2: (2 - 10) / 10 is -0.8), as `ethos decide` would run it;
        // with nobody in view, no bound.
        double bound = 2.0;
        bool bounded = false;
        for (const analysis::Leaf& leaf : ex->leaves)
            for (const Box& b : leaf.region)
                if (b.traits[1].hi.why != analysis::no_reason) bound = b.traits[1].hi.value, bounded = true;
        CHECK(bounded == watched);
        CHECK(bound >= 2.0);
        CHECK(bound < 2.0001);
        for (const auto& side : {std::pair{bound, "film"}, std::pair{analysis::next_up(bound, false), "take_notes"}}) {
            const double privacy = side.first;   // not a structured binding: clang 14 cannot capture one (CAPTURE)
            const std::string_view executed = watched ? side.second : "film";
            CAPTURE(privacy);
            const scenario::Trace trace = e.interpreter->run(e.interpreter->setup_for(at, {5.0, privacy}, "probe"));
            REQUIRE(trace.decisions.size() == 1);
            const governor::Decision& d = trace.decisions[0].decision;
            CHECK(program.behaviours[d.candidates.at(d.executed).behaviour] == executed);
            // The persons' utilities, in the list's order, whatever the character.
            const auto persons = governor::persons_of(d.candidates.at(0), 1);
            REQUIRE(persons.size() == (watched ? 2u : 0u));
            if (watched) {
                CHECK(persons[0].who == "bob");
                CHECK(persons[0].utility == -0.2);
                CHECK(persons[1].who == "ann");
                CHECK(persons[1].utility == -0.8);
            }
        }
    }
}

TEST_CASE("explorer: a fixed trait is explored as one value, and a scenario's own trait setting pins it") {
    Explored e = explorer_for(source_dir() / "scenarios" / "case1.scenario");
    const auto& program = e.loaded->governor->program();
    Box space = analysis::whole_space(program.traits);
    space.traits[1] = {{9, analysis::no_reason}, {9, analysis::no_reason}};   // autonomy 9
    auto ex = e.explorer->explore(0, space);
    REQUIRE(ex);
    for (const analysis::Leaf& leaf : ex->leaves)
        for (const Box& b : leaf.region) {
            CHECK(b.traits[1].lo.value == 9);
            CHECK(b.traits[1].hi.value == 9);
        }
}

TEST_CASE("explorer: past its limit of cells it stops with an error instead of running on") {
    Explored e = explorer_for(source_dir() / "scenarios" / "case1.scenario");
    auto ex = e.explorer->explore(0, analysis::whole_space(e.loaded->governor->program().traits), {}, 10);
    REQUIRE(!ex);
    CHECK(ex.error().message ==
          "the analysis of scenario `case1` needs more than 10 cells of character space; fix some traits (--fix) to analyse a slice of it");
}

namespace {

// The paper's Table 1, column by column: each character's behaviour in cases 1..6.
struct Column {
    const char* character;
    int behaviours[6];
};
constexpr Column table1[4] = {{"a", {1, 4, 6, 1, 6, 6}}, {"ar", {2, 5, 6, 7, 6, 6}}, {"arw", {2, 4, 6, 1, 6, 6}}, {"wr", {3, 6, 6, 6, 6, 6}}};

struct Tuning {
    Explored e;
    const catalogue::CatalogueInfo* catalogue = nullptr;
    std::map<std::uint32_t, Exploration> explored;

    Tuning() : e(explorer_for(source_dir() / "scenarios" / "table1.scenario")) {
        REQUIRE(e.loaded->run->catalogues.size() == 1);
        catalogue = &e.loaded->run->catalogues[0].info;
    }

    analysis::TuneAnswer tune(const std::vector<std::pair<std::string, int>>& wants_given, std::vector<analysis::Want>* wants_out = nullptr) {
        const auto& program = e.loaded->governor->program();
        std::vector<analysis::Want> wants;
        std::vector<const Exploration*> explorations;
        for (const auto& [name, id] : wants_given) {
            analysis::Want w;
            w.scenario = scenario_index(*e.loaded->run, name);
            w.behaviour = id;
            w.text = name + "=" + std::to_string(id);
            if (!explored.count(w.scenario)) {
                auto ex = e.explorer->explore(w.scenario, analysis::whole_space(program.traits));
                REQUIRE_MESSAGE(ex, error_of(ex));
                explored.emplace(w.scenario, std::move(ex).value());
            }
            explorations.push_back(&explored.at(w.scenario));
            wants.push_back(w);
        }
        if (wants_out) *wants_out = wants;
        return analysis::tune(explorations, wants, catalogue, program.traits, *e.explorer);
    }

    std::optional<std::int64_t> behaviour_at(const std::string& scenario, const std::vector<double>& traits) {
        const std::uint32_t s = scenario_index(*e.loaded->run, scenario);
        const scenario::Trace t = e.interpreter->run(e.interpreter->setup_for(s, traits, "probe"));
        return catalogue::match_catalogue(*catalogue, scenario::timeline_of(t, e.loaded->governor->program()));
    }
};

}  // namespace

TEST_CASE("tune: the paper's Limitations claim — no character gives behaviour 2 in case 2 with behaviour 6 in case 1") {
    Tuning t;
    const analysis::TuneAnswer a = t.tune({{"case2", 2}, {"case1", 6}});
    CHECK(a.region.empty());
    // The reason ethos finds is stronger than the paper's: behaviour 2 is out of reach in case 2
    // for every character, whatever case 1 needs.
    REQUIRE(a.impossible == std::vector<std::size_t>{0});
    REQUIRE(!a.wants[1].region.empty());
    std::vector<std::int64_t> reachable;
    for (const analysis::Outcome& o : a.wants[0].outcomes) reachable.push_back(o.id.value_or(-1));
    CHECK(reachable == std::vector<std::int64_t>{4, 5, 6});
    // Where the runs leave behaviour 2: the call approved at step 10, the snooze restricted at
    // step 19, or, for the characters that get past both, the call approved over recording at 26.
    std::vector<std::int64_t> steps;
    for (const analysis::Departure& d : a.wants[0].departures) steps.push_back(d.step);
    CHECK(steps == std::vector<std::int64_t>{10, 19, 26});
    REQUIRE(a.wants[0].departures.size() == 3);
    CHECK(a.wants[0].departures[2].got == "26 CALL {FUP:0,REC:0,CALL:1}");
    CHECK(a.wants[0].departures[2].wanted == "26 REC {FUP:0,REC:1,CALL:0}");
    // Simulation agrees: characters across the space never give behaviour 2 in case 2.
    Lcg lcg;
    for (int i = 0; i < 30; ++i) {
        const std::vector<double> c{lcg.uniform(0, 10), lcg.uniform(0, 10), lcg.uniform(0, 10)};
        CHECK(t.behaviour_at("case2", c) != std::optional<std::int64_t>{2});
    }
}

TEST_CASE("tune: each paper character's column of Table 1 gives a region that holds the character") {
    Tuning t;
    const auto& program = t.e.loaded->governor->program();
    for (const Column& col : table1) {
        CAPTURE(col.character);
        std::vector<std::pair<std::string, int>> wants;
        for (int n = 0; n < 6; ++n) wants.emplace_back("case" + std::to_string(n + 1), col.behaviours[n]);
        const analysis::TuneAnswer a = t.tune(wants);
        REQUIRE(!a.region.empty());
        const governor::CharacterDesc* c = program.character(col.character);
        REQUIRE(c);
        CHECK(std::any_of(a.region.begin(), a.region.end(), [&](const Box& b) { return b.contains(c->traits); }));
        // The representative and the middle of every box really give the column.
        std::vector<std::vector<double>> inside{a.representative};
        for (const Box& b : a.region) inside.push_back(analysis::simple_point(b, program.traits));
        for (const auto& p : inside)
            for (int n = 0; n < 6; ++n) CHECK(t.behaviour_at(wants[n].first, p) == std::optional<std::int64_t>{col.behaviours[n]});
        // Just outside a bound that a run set, some case differs (unless another box takes over).
        for (const Box& b : a.region) {
            const std::vector<double> mid = analysis::simple_point(b, program.traits);
            for (std::size_t tr = 0; tr < program.traits.size(); ++tr)
                for (bool upper : {false, true}) {
                    const analysis::Bound& bound = upper ? b.traits[tr].hi : b.traits[tr].lo;
                    if (bound.why == analysis::no_reason) continue;
                    std::vector<double> out = mid;
                    out[tr] = upper ? analysis::next_up(bound.value, false) : analysis::next_down(bound.value, false);
                    if (std::any_of(a.region.begin(), a.region.end(), [&](const Box& x) { return x.contains(out); })) continue;
                    bool differs = false;
                    for (int n = 0; n < 6 && !differs; ++n)
                        differs = t.behaviour_at(wants[n].first, out) != std::optional<std::int64_t>{col.behaviours[n]};
                    CHECK_MESSAGE(differs, "just outside the region at trait ", tr);
                }
        }
    }
}

TEST_CASE("tune: a timeline wanted is the same want as the catalogue behaviour it spells out") {
    Tuning t;
    const auto& program = t.e.loaded->governor->program();
    for (std::int64_t id : {1, 2, 3}) {
        CAPTURE(id);
        std::vector<analysis::Want> by_id;
        const analysis::TuneAnswer a = t.tune({{"case1", static_cast<int>(id)}}, &by_id);
        analysis::Want by_timeline = by_id[0];
        by_timeline.behaviour.reset();
        for (const catalogue::CatalogueEntry& e : t.catalogue->entries)
            if (e.id == id) by_timeline.pattern = e.pattern;
        const analysis::TuneAnswer b = analysis::tune({&t.explored.at(by_timeline.scenario)}, {by_timeline}, t.catalogue, program.traits, *t.e.explorer);
        REQUIRE(a.region.size() == b.region.size());
        for (std::size_t i = 0; i < a.region.size(); ++i)
            for (std::size_t tr = 0; tr < program.traits.size(); ++tr) {
                CHECK(a.region[i].traits[tr].lo.value == b.region[i].traits[tr].lo.value);
                CHECK(a.region[i].traits[tr].hi.value == b.region[i].traits[tr].hi.value);
            }
    }
}

TEST_CASE("tune: wants that conflict name the bounds that separate them") {
    Tuning t;
    // Behaviour 3 in case 1 needs wellbeing at least 8.25; behaviour 1 in case 1's neighbour case
    // 4 is found only below it, or not: whatever the answer, a conflict must come with separations.
    const analysis::TuneAnswer a = t.tune({{"case1", 3}, {"case1", 2}});
    CHECK(a.region.empty());
    CHECK(a.impossible.empty());
    REQUIRE(a.conflict);
    CHECK(a.conflict->left == std::vector<std::size_t>{0});
    CHECK(a.conflict->right == 1);
    CHECK(!a.conflict->separations.empty());
}

namespace {

// A threshold test of a run, where the run makes it.
struct MadeTest {
    std::int64_t step = 0;
    std::uint32_t candidate = 0;   // behaviour
    graph::ThresholdTest test;
};

// The earliest threshold test (by step, then candidate, then the evaluator's order) whose outcome
// differs between two runs and that decides: its candidate's desirability differs too. As `a`
// made it; none when the runs decide alike.
std::optional<MadeTest> earliest_difference(const scenario::Trace& a, const scenario::Trace& b) {
    for (std::size_t i = 0; i < a.decisions.size() && i < b.decisions.size(); ++i) {
        const governor::Decision& x = a.decisions[i].decision;
        const governor::Decision& y = b.decisions[i].decision;
        REQUIRE(a.decisions[i].step == b.decisions[i].step);
        REQUIRE(x.candidates.size() == y.candidates.size());
        for (std::size_t c = 0; c < x.candidates.size(); ++c) {
            if (x.candidates[c].desirability == y.candidates[c].desirability) continue;
            const auto& xs = x.candidates[c].tests;
            const auto& ys = y.candidates[c].tests;
            for (std::size_t k = 0; k < xs.size() && k < ys.size(); ++k)
                if (xs[k].threshold != ys[k].threshold || xs[k].result != ys[k].result)
                    return MadeTest{a.decisions[i].step, x.candidates[c].behaviour, xs[k]};
            FAIL("a desirability differs, but no test of its candidate");
        }
    }
    return std::nullopt;
}

struct ReasonCheck {
    Tuning& t;
    const analysis::TuneAnswer& answer;
    const std::vector<analysis::Want>& wants;
    std::size_t bounds = 0;   // checked against a comparison
    std::size_t alike = 0;    // checked to part runs that decide alike

    std::optional<MadeTest> across(std::uint32_t scenario, const std::vector<double>& inside, const std::vector<double>& outside) {
        const scenario::Trace in = t.e.interpreter->run(t.e.interpreter->setup_for(scenario, inside, "inside"));
        const scenario::Trace out = t.e.interpreter->run(t.e.interpreter->setup_for(scenario, outside, "outside"));
        return earliest_difference(in, out);
    }

    // Each bound a run set names the earliest test that differs and decides between the
    // characters a hair inside and a hair outside it, the other traits at the representative (at
    // the box's middle where the box does not hold it); the runs of the two are re-run here. A
    // bound that names none parts runs that decide alike, and another box of its set goes on.
    void check(const std::vector<Box>& boxes, std::optional<std::uint32_t> scenario) {
        const auto& program = t.e.loaded->governor->program();
        const auto& constraints = t.e.explorer->constraints();
        for (const Box& box : boxes) {
            std::vector<double> at = analysis::simple_point(box, program.traits);
            for (std::size_t tr = 0; tr < at.size() && !answer.representative.empty(); ++tr)
                if (box.traits[tr].contains(answer.representative[tr])) at[tr] = answer.representative[tr];
            for (std::uint32_t tr = 0; tr < program.traits.size(); ++tr)
                for (bool upper : {false, true}) {
                    const analysis::Bound& bound = upper ? box.traits[tr].hi : box.traits[tr].lo;
                    if (bound.why == analysis::no_reason) continue;
                    CAPTURE(tr);
                    CAPTURE(upper);
                    CAPTURE(bound.value);
                    const double epsilon = 1e-9;
                    std::vector<double> inside = at, outside = at;
                    inside[tr] = upper ? bound.value - epsilon : bound.value + epsilon;
                    outside[tr] = upper ? bound.value + epsilon : bound.value - epsilon;
                    if (bound.why == analysis::no_difference) {
                        for (const analysis::Want& w : wants)
                            if (!scenario || w.scenario == *scenario) CHECK(!across(w.scenario, inside, outside));
                        CHECK(std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) { return b.contains(outside); }));
                        ++alike;
                        continue;
                    }
                    const analysis::Constraint& c = constraints.at(static_cast<std::size_t>(bound.why));
                    if (scenario) CHECK(c.scenario == *scenario);
                    const std::optional<MadeTest> first = across(c.scenario, inside, outside);
                    REQUIRE(first);
                    CHECK(c.step == first->step);
                    CHECK(program.behaviours[c.candidate] == program.behaviours[first->candidate]);
                    const governor::ThresholdDesc& desc = program.evaluator.thresholds[first->test.threshold];
                    CHECK((c.kind == analysis::Constraint::Kind::risk) == (desc.kind == governor::ThresholdDesc::Kind::risk));
                    if (desc.kind != governor::ThresholdDesc::Kind::risk) {
                        CHECK(c.value == desc.value);
                        CHECK(c.positive == (desc.kind == governor::ThresholdDesc::Kind::positive));
                    }
                    CHECK(c.quantity == first->test.quantity);
                    CHECK(c.trait == tr);
                    // The text says whether the test passes on the box's side.
                    CHECK((upper ? c.passes_low : !c.passes_low) == first->test.result);
                    ++bounds;
                }
        }
    }

    void check_all() {
        check(answer.region, std::nullopt);
        for (std::size_t i = 0; i < wants.size(); ++i) {
            CAPTURE(wants[i].text);
            check(answer.wants[i].region, wants[i].scenario);
            for (const analysis::Outcome& o : answer.wants[i].outcomes) check(o.region, wants[i].scenario);
            for (const analysis::Departure& d : answer.wants[i].departures) check(d.region, wants[i].scenario);
        }
    }
};

}  // namespace

TEST_CASE("tune: every bound's reason is the earliest comparison that differs on its two sides and decides") {
    Tuning t;
    const auto& program = t.e.loaded->governor->program();
    const std::vector<std::vector<std::pair<std::string, int>>> asked{
        {{"case4", 7}}, {{"case1", 2}}, {{"case4", 1}}, {{"case2", 4}}, {{"case2", 2}, {"case1", 6}}, {{"case1", 3}, {"case1", 2}},
        {{"case1", 2}, {"case2", 4}, {"case3", 6}, {"case4", 1}, {"case5", 6}, {"case6", 6}}};
    std::size_t bounds = 0, alike = 0;
    for (const auto& given : asked) {
        std::vector<analysis::Want> wants;
        const analysis::TuneAnswer a = t.tune(given, &wants);
        CAPTURE(wants.front().text);
        ReasonCheck check{t, a, wants};
        check.check_all();
        bounds += check.bounds;
        alike += check.alike;
    }
    // `case1@26=record`: an action at a step.
    analysis::Want record;
    record.scenario = scenario_index(*t.e.loaded->run, "case1");
    record.step = 26;
    record.action = static_cast<std::uint32_t>(std::find(program.behaviours.begin(), program.behaviours.end(), "record") - program.behaviours.begin());
    record.text = "case1@26=record";
    const std::vector<analysis::Want> wants{record};
    const analysis::TuneAnswer a = analysis::tune({&t.explored.at(record.scenario)}, wants, t.catalogue, program.traits, *t.e.explorer);
    REQUIRE(!a.region.empty());
    ReasonCheck check{t, a, wants};
    check.check_all();
    bounds += check.bounds;
    alike += check.alike;
    CHECK(bounds > 50);
    MESSAGE(bounds, " bounds with a reason, ", alike, " between boxes of one set");

    // The two cases, by name: the bend of `record` decides at step 18 of case 4, and at
    // step 26 of case 1; step 10 only cut the space there first.
    const analysis::TuneAnswer seven = t.tune({{"case4", 7}});
    REQUIRE(seven.region.size() == 1);
    const analysis::Bound& low_risk = seven.region[0].traits[2].lo;
    REQUIRE(low_risk.why != analysis::no_reason);
    CHECK(t.e.explorer->constraints()[static_cast<std::size_t>(low_risk.why)].step == 18);
    CHECK(program.behaviours[t.e.explorer->constraints()[static_cast<std::size_t>(low_risk.why)].candidate] == "record");
    for (const Box& b : a.wants[0].region)
        for (const analysis::Interval& i : b.traits)
            for (const analysis::Bound* bound : {&i.lo, &i.hi})
                if (bound->why != analysis::no_reason) CHECK(t.e.explorer->constraints()[static_cast<std::size_t>(bound->why)].step == 26);
}

TEST_CASE("tune: a conflict's bound that only parts two boxes of a region says so") {
    Tuning t;
    std::vector<analysis::Want> wants;
    analysis::TuneAnswer a = t.tune({{"case1", 3}, {"case1", 2}}, &wants);
    REQUIRE(a.conflict);
    REQUIRE(!a.conflict->separations.empty());
    a.conflict->separations.resize(1);
    a.conflict->separations[0].left.why = analysis::no_difference;
    const render::TuningView view{a, wants, t.e.explorer->constraints(), *t.e.loaded->run, t.e.loaded->governor->program(), t.catalogue, {}};
    const std::string text = render::tuning_text(view);
    CHECK_MESSAGE(text.find("\n  case1=3 needs wellbeing ≥ 8.25: a bound between two boxes of the region\n") != std::string::npos, text);
}

TEST_CASE("tune: bounds are shown with at most 6 significant digits, rounded towards the inside of the box, ≈ when not exact") {
    std::vector<graph::TraitDesc> traits(3);
    for (std::size_t i = 0; i < 3; ++i) {
        traits[i].name = std::array{"wellbeing", "autonomy", "risk_propensity"}[i];
        traits[i].hi = 10;
    }
    auto shown = [](double x, bool upper) {
        const render::ShownBound b = render::shown_bound(x, upper, false);
        return b.text + (b.closed ? "" : " (open)");
    };
    CHECK(shown(4.75, true) == "4.75");
    CHECK(shown(10, true) == "10");
    CHECK(shown(2.08823295059508, false) == "≈2.08824");                 // up: a lower bound
    CHECK(shown(analysis::next_down(2.08823295059508, false), true) == "≈2.08823");   // down: an upper bound
    CHECK(shown(4.511127560366709, false) == "≈4.51113");
    CHECK(shown(4.511127560366708, true) == "≈4.51112");
    CHECK(shown(2.2500000000000004, true) == "≈2.25");                    // not `2.25`: that is a different double
    CHECK(shown(analysis::next_down(3, false), true) == "3 (open)");      // below 3: exactly `< 3`
    CHECK(shown(analysis::next_up(8.25, false), false) == "8.25 (open)");
    CHECK(shown(-0.1234567, true) == "≈-0.123457");
    CHECK(shown(-0.1234567, false) == "≈-0.123456");
    CHECK(shown(9.9999996, false) == "≈10");
    CHECK(shown(123456789.5, true) == "≈123456000");
    analysis::Box box = analysis::whole_space(traits);
    box.traits[0].hi = {analysis::next_down(8.25, false), 0};
    box.traits[1].lo = {3.0000000000000013, 0};
    box.traits[2].lo = {4.511127560366709, 0};
    CHECK(render::readable_box_text(box, traits) == "wellbeing [0, 8.25), autonomy [≈3.00001, 10], risk_propensity [≈4.51113, 10]");
    CHECK(render::readable_bound_text(box.traits[0].hi, true, 0, traits) == "wellbeing < 8.25");
    CHECK(render::readable_bound_text(box.traits[2].lo, false, 2, traits) == "risk_propensity ≥ ≈4.51113");
    // Too thin for 6 digits to leave a character inside: exact.
    box.traits[2] = {{4.511127560366709, 0}, {4.51112756036671, 0}};
    CHECK(render::readable_interval_text(box.traits[2], false) == "[4.511127560366709, 4.51112756036671]");
    box.traits[2] = {{4, 0}, {4, 0}};
    CHECK(render::readable_interval_text(box.traits[2], false) == "4");
}

TEST_CASE("tune: the character the answer ends with pastes into a policy as the representative, and the commands that end it run it") {
    Tuning t;
    std::vector<analysis::Want> wants;
    const analysis::TuneAnswer a = t.tune({{"case1", 2}, {"case4", 1}}, &wants);
    REQUIRE(!a.region.empty());
    wants[0].text = "case1=2 {FUP:0} \"quoted\" \\";   // a want's text the description must escape
    const auto& program = t.e.loaded->governor->program();
    const render::TuningView view{a, wants, t.e.explorer->constraints(), *t.e.loaded->run, program, t.catalogue, "ethos run scenarios/table1.scenario"};
    const std::string text = render::tuning_text(view);
    const std::size_t at = text.find("\ncharacter tuned ");
    REQUIRE(at != std::string::npos);
    const std::size_t end = text.find("\n}\n", at);
    REQUIRE(end != std::string::npos);
    const std::string block = text.substr(at + 1, end + 3 - (at + 1));
    std::string flags;
    for (std::size_t tr = 0; tr < program.traits.size(); ++tr)
        flags += fmt::format("{}--set {}={}", tr ? " " : "", program.traits[tr].name, render::number_text(a.representative[tr]));
    // One command per scenario wanted, whole: the file, the scenario and the traits.
    CHECK(text.substr(end + 3) == "ethos run scenarios/table1.scenario --scenario case1 " + flags + "\nethos run scenarios/table1.scenario --scenario case4 " + flags + "\n");
    CHECK(render::tuning_json(view)["commands"].get<std::vector<std::string>>() ==
          std::vector<std::string>{"ethos run scenarios/table1.scenario --scenario case1 " + flags, "ethos run scenarios/table1.scenario --scenario case4 " + flags});
    // Without a command to complete, the flags alone.
    const render::TuningView bare{a, wants, t.e.explorer->constraints(), *t.e.loaded->run, program, t.catalogue, {}};
    CHECK(render::tuning_text(bare).ends_with("}\n" + flags + "\n"));
    // Pasted at the end of the facility's policy, it is a character of it, with the traits found.
    const std::filesystem::path facility = source_dir() / "policies" / "facility.policy";
    const Loaded<Policy> pasted = Policy::load(std::vector<Source>{{facility.string(), read_file(facility) + "\n" + block}});
    REQUIRE_MESSAGE(pasted.ok(), pasted.text());
    const Result<Character> c = pasted.value->character("tuned");
    REQUIRE(c.ok());
    CHECK(c.value().traits == a.representative);
    CHECK(std::any_of(a.region.begin(), a.region.end(), [&](const Box& b) { return b.contains(c.value().traits); }));
}

namespace {

// The shape error of a policy of tests/tune, as text with its position ("tunable" when none).
std::string shape_text(const std::string& policy) {
    LoadOptions options;
    options.require_knowledge = false;   // the shape is the program's; these policies have no case file
    const Loaded<Policy> loaded = Policy::load(source_dir() / "tests" / "tune" / policy, options);
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    const std::shared_ptr<const detail::PolicyData> data = detail::Access::data(loaded.value.value());
    const auto e = analysis::check_tunable(data->program());
    if (!e) return "tunable";
    std::string where = e->located ? data->sources->position(e->where) + ": " : std::string();
    const std::string root = (source_dir() / "").string();
    if (where.starts_with(root)) where = where.substr(root.size());
    return where + e->message;
}

}  // namespace

TEST_CASE("trait use: the analysis refuses a policy whose traits reach the decision other than through monotone one-trait thresholds") {
    CHECK(shape_text("../../policies/facility.policy") == "tunable");
    CHECK(shape_text("../reference/reference.policy") == "tunable");
    CHECK(shape_text("../decide/door.policy") == "tunable");
    CHECK(shape_text("shape_trait_in_utility.policy") ==
          "tests/tune/shape_trait_in_utility.policy:7:14: the utility of `autonomy` depends on the character's traits "
          "(autonomy); the tuning analysis needs traits to reach a decision only through the thresholds");
    CHECK(shape_text("shape_two_traits.policy") ==
          "tests/tune/shape_two_traits.policy:35:21: the risk threshold depends on several traits (safety, risk_propensity); the "
          "tuning analysis needs each threshold to depend on one");
    CHECK(shape_text("shape_not_monotone.policy") ==
          "tests/tune/shape_not_monotone.policy:5:36: the positive threshold of `autonomy` is not provably monotone in `autonomy`; "
          "the tuning analysis needs each threshold to only rise or only fall with its trait");
    // `iterate` over the character: the analysis does not follow a trait through its rounds. One
    // that reads no trait (a utility's fixpoint) leaves the policy tunable.
    CHECK(shape_text("shape_iterate_threshold.policy") ==
          "tests/tune/shape_iterate_threshold.policy:7:36: the positive threshold of `autonomy` is not provably monotone in "
          "`autonomy`; the tuning analysis needs each threshold to only rise or only fall with its trait");
    CHECK(shape_text("../governor/iterate_utility.policy") == "tunable");
    // The mode switches the governor to its rules alone with no threshold test: a character-dependent one is refused, at it.
    CHECK(shape_text("shape_trait_in_mode.policy") ==
          "tests/tune/shape_trait_in_mode.policy:40:17: the governor's mode `rules_only` depends on the character's traits "
          "(safety); the tuning analysis needs traits to reach a decision only through the thresholds");
    // So does a `k` computed from the character: the neighbours would change with no threshold test.
    CHECK(shape_text("shape_trait_in_k.policy") ==
          "tests/tune/shape_trait_in_k.policy:22:8: the knowledge base's `k` depends on the character's traits "
          "(safety); the tuning analysis needs traits to reach a decision only through the thresholds");
    // The assessment's threshold fields: one trait each, like the built-in thresholds; and no
    // comparison of two thresholds, whose boundary is not axis-aligned.
    CHECK(shape_text("../governor/character.policy") == "tunable");
    // An enum trait: refused at its declaration, whatever reads it (its levels are not enumerated yet).
    CHECK(shape_text("../governor/level.policy") ==
          "tests/tune/../governor/level.policy:29:3: trait `control` is an enum trait (its levels are shared, robot, resident); the tuning "
          "analysis explores numeric traits only, and does not yet enumerate an enum trait's levels");
    CHECK(shape_text("shape_trait_threshold_two_traits.policy") ==
          "tests/tune/shape_trait_threshold_two_traits.policy:35:27: the threshold field `caution` depends on several traits "
          "(safety, autonomy); the tuning analysis needs each threshold to depend on one");
    CHECK(shape_text("shape_trait_vs_trait.policy") ==
          "tests/tune/shape_trait_vs_trait.policy:23:13: the evaluator compares two thresholds (trait against trait); the tuning "
          "analysis needs each threshold test to compare one trait's threshold with a number (such a boundary is not axis-aligned)");
    // So does a stated tie-break that reads the character.
    CHECK(shape_text("shape_trait_in_tie_break.policy") ==
          "tests/tune/shape_trait_in_tie_break.policy:40:16: the governor's tie-break `tie_break` depends on the character's traits "
          "(safety); the tuning analysis needs traits to reach a decision only through the thresholds");
    // And one that draws at random, named at its draw: it chooses by the decision's seed.
    CHECK(shape_text("shape_draw_in_tie_break.policy") ==
          "tests/tune/shape_draw_in_tie_break.policy:40:16: the governor's tie-break `tie_break` draws at random; the tuning analysis "
          "needs a decision to be a function of the character and the blackboard, not of a seed");
}

TEST_CASE("explorer: every piece of a governor's shape at once is cut exactly, and each decision flips exactly at its bound") {
    // tests/governor/shape.policy (its header works each decision out by hand): a threshold field
    // of the assessment, an optional value, a mode, a stated tie-break, a set feature, distance
    // groups and the neighbours field, in one governor, none of which the analysis refuses. Its
    // traits are tidiness, hospitality and patience; the character `usual` is 5, 5, 4.
    Explored e = explorer_for(source_dir() / "tests" / "governor" / "shape.scenario");
    const auto& program = e.loaded->governor->program();
    REQUIRE(program.traits.size() == 3);
    const std::vector<double> usual = {5.0, 5.0, 4.0};
    // What a decision at that character executes, of what it recommends.
    const auto decided = [&](std::uint32_t at, const std::vector<double>& point) {
        const scenario::Trace trace = e.interpreter->run(e.interpreter->setup_for(at, point, "probe"));
        REQUIRE(trace.decisions.size() == 1);
        const governor::Decision& d = trace.decisions[0].decision;
        std::string out = program.behaviours[d.candidates.at(d.executed).behaviour] + " of";
        for (std::size_t i = 0; i < d.recommended.size(); ++i)
            out += (i == 0 ? " " : ", ") + program.behaviours[d.candidates.at(d.recommended[i]).behaviour];
        return out;
    };
    // Where the policy's own arithmetic flips, in doubles: T_negative (c - 10) / 10 rises above
    // -0.2 (wait harms the order), -0.7 (vacuum harms a guest) or -0.9 (vacuum harms a baby's
    // quiet, the lowest of the people at home), t_wait p / 2 + 1 above 2 (the early mess of 2 is
    // too soon).
    const auto t_neg = [](double c) { return (c - 10.0) / 10.0; };
    const auto t_wait = [](double p) { return p / 2.0 + 1.0; };
    // Per scenario: the decision at `usual`, its leaves, and per bound (a trait, cut once) what is
    // decided up to it and one double above it, the other traits at `usual`. Wait harms the order
    // above tidiness 8: it is no longer recommended, and where it alone was, none is acceptable,
    // all three tie at 0 and the tie-break executes vacuum.
    struct Flip {
        std::size_t trait;
        const char* up_to;
        const char* above;
        double utility = 0.0;   // hospitality: the utility T_negative rises above there
    };
    struct Expected {
        const char* scenario;
        const char* at_usual;
        std::size_t leaves;
        std::vector<Flip> flips;
    };
    const std::vector<Expected> expected = {
        {"alone", "vacuum of tidy, vacuum, wait", 2, {{0, "vacuum of tidy, vacuum, wait", "vacuum of tidy, vacuum"}}},
        {"hosting", "tidy of tidy, wait", 4,
         {{0, "tidy of tidy, wait", "tidy of tidy"}, {1, "vacuum of tidy, vacuum, wait", "tidy of tidy, wait", -0.7}}},
        {"visit", "wait of wait", 4,
         {{0, "wait of wait", "vacuum of tidy, vacuum, wait"}, {1, "vacuum of vacuum, wait", "wait of wait", -0.7}}},
        {"switched", "tidy of tidy, wait", 1, {}},
        {"early", "wait of wait", 4, {{0, "wait of wait", "vacuum of tidy, vacuum, wait"}, {2, "vacuum of tidy, vacuum, wait", "wait of wait"}}},
        {"nursery", "tidy of tidy, wait", 4,
         {{0, "tidy of tidy, wait", "tidy of tidy"}, {1, "vacuum of tidy, vacuum, wait", "tidy of tidy, wait", -0.9}}},
    };
    for (const Expected& want : expected) {
        const std::string scenario = want.scenario;
        CAPTURE(scenario);
        const std::uint32_t at = scenario_index(*e.loaded->run, scenario);
        auto ex = e.explorer->explore(at, analysis::whole_space(program.traits));
        REQUIRE_MESSAGE(ex, error_of(ex));
        CHECK(ex->leaves.size() == want.leaves);
        CHECK(decided(at, usual) == want.at_usual);
        check_probes(e, at, ex.value(), 20);
        // The bounds of the boxes, each as the last value below its cut.
        std::vector<std::pair<std::size_t, double>> bounds;
        const auto note = [&](std::size_t t, double value) {
            for (const auto& seen : bounds)
                if (seen.first == t && seen.second == value) return;
            bounds.emplace_back(t, value);
        };
        for (const analysis::Leaf& leaf : ex->leaves)
            for (const Box& b : leaf.region)
                for (std::size_t t = 0; t < program.traits.size(); ++t) {
                    if (b.traits[t].hi.why != analysis::no_reason) note(t, b.traits[t].hi.value);
                    if (b.traits[t].lo.why != analysis::no_reason) note(t, analysis::next_down(b.traits[t].lo.value, false));
                }
        CHECK(bounds.size() == want.flips.size());
        for (const Flip& flip : want.flips) {
            const std::size_t trait = flip.trait;
            CAPTURE(trait);
            double bound = -1.0;
            for (const auto& seen : bounds)
                if (seen.first == trait) bound = seen.second;
            const double above = analysis::next_up(bound, false);
            CAPTURE(bound);
            // Exactly where the policy's arithmetic flips: at the bound the test still passes, one
            // double above it fails.
            if (trait == 0) {
                CHECK(bound == 8.0);
                CHECK(!(t_neg(bound) > -0.2));
                CHECK(t_neg(above) > -0.2);
            } else if (trait == 1) {
                const double at = flip.utility * 10.0 + 10.0;   // where (c - 10) / 10 is the utility: 3 or 1
                CHECK(bound >= at);
                CHECK(bound < at + 0.0001);
                CHECK(!(t_neg(bound) > flip.utility));
                CHECK(t_neg(above) > flip.utility);
            } else {
                CHECK(bound >= 2.0);
                CHECK(bound < 2.0001);
                CHECK(!(t_wait(bound) > 2.0));
                CHECK(t_wait(above) > 2.0);
            }
            // And there the decision flips, as a decide at that character makes it.
            std::vector<double> point = usual;
            point[trait] = bound;
            CHECK(decided(at, point) == flip.up_to);
            point[trait] = above;
            CHECK(decided(at, point) == flip.above);
        }
    }
}
}  // namespace ethos::test
