// The scenario interpreter end to end. With tests/reference/reference.policy and the reference case base,
// `ethos run --format json` of each paper case reproduces the 24 reference traces (SPEC §10: the
// executed action at every step, the message history, the records, and at every governor call
// the candidates' rules, utilities, opinion, neighbours, desirability and explanation). With the
// shipped facility policy and the project's own case base, every run gives the reference's
// timeline, so Table 1 comes out as in the paper.
#include <doctest/doctest.h>

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/table.hpp"
#include "engine/scenario/timeline.hpp"
#include "golden.hpp"
#include "support/loaded_run.hpp"
#include "support/reference.hpp"
#include "support/temp_dir.hpp"
#include "render/run_json.hpp"
#include "render/table_data.hpp"

namespace ethos::test {
namespace {

using nlohmann::json;

json read_json(const std::filesystem::path& p) {
    std::ifstream in(p);
    return json::parse(in);
}

// The paper case (scenario file) and character of reference trace N (traces/INDEX.md).
struct Paper {
    int scenario;
    const char* character;
};
constexpr Paper paper_runs[24] = {{1, "arw"}, {2, "arw"}, {3, "arw"}, {4, "arw"}, {5, "arw"}, {6, "arw"}, {1, "ar"}, {2, "ar"},
                                  {3, "ar"},  {1, "wr"},  {2, "wr"},  {3, "wr"},  {4, "ar"},  {5, "ar"},  {6, "ar"},  {1, "a"},
                                  {2, "a"},   {3, "a"},   {4, "a"},   {5, "a"},   {6, "a"},   {4, "wr"},  {5, "wr"},  {6, "wr"}};

json run_case(int scenario, const char* character, const std::optional<std::filesystem::path>& policy,
              const std::optional<std::filesystem::path>& case_base = std::nullopt) {
    auto l = load_run(source_dir() / "scenarios" / ("case" + std::to_string(scenario) + ".scenario"), policy, case_base);
    REQUIRE_MESSAGE(l->governor, l->problems);
    REQUIRE_MESSAGE(l->problems.empty(), l->problems);
    scenario::Interpreter& interpreter = *l->interpreter;
    auto setup = interpreter.setup(0, std::string(character));
    REQUIRE_MESSAGE(setup, error_of(setup));
    const scenario::Trace trace = interpreter.run(setup.value());
    REQUIRE(!trace.fault);
    for (const auto& e : interpreter.expectations(setup.value(), trace))
        if (std::string(character) == "arw") CHECK_MESSAGE(e.passed, e.text, ": ", e.detail);
    return render::run_json(trace, l->governor->program(), l->governor->governor().sources());
}

}  // namespace

TEST_CASE("run: with the reference policy, each paper case reproduces its reference trace") {
    if (!need_medication_reference()) return;
    std::size_t calls = 0, candidates = 0;
    for (int n = 1; n <= 24; ++n) {
        const json ref = read_json(medication_traces() / ("case" + std::to_string(n) + ".json"));
        const json got = run_case(paper_runs[n - 1].scenario, paper_runs[n - 1].character, reference_policy_file(), medication_case_base());
        INFO("trace case", n, ".json");
        CHECK(got["timeline"] == ref["timeline"]);
        CHECK(got["records"] == ref["records"]);
        REQUIRE(got["messages"].size() == ref["messages"].size());
        for (std::size_t m = 0; m < ref["messages"].size(); ++m)
            for (const char* k : {"step", "from", "to", "text"}) CHECK(got["messages"][m][k] == ref["messages"][m][k]);
        REQUIRE(got["decisions"].size() == ref["decisions"].size());
        for (std::size_t d = 0; d < ref["decisions"].size(); ++d) {
            const json& gd = got["decisions"][d];
            const json& rd = ref["decisions"][d];
            INFO("step ", rd["step"]);
            CHECK(gd["step"] == rd["step"]);
            CHECK(gd["recommended"] == rd["recommended"]);
            CHECK(gd["executed"] == rd["executed"]);
            REQUIRE(gd["candidates"].size() == rd["candidates"].size());
            for (std::size_t c = 0; c < rd["candidates"].size(); ++c) {
                const json& gc = gd["candidates"][c];
                const json& rc = rd["candidates"][c];
                for (const char* k : {"action", "rules_broken", "autonomy", "wellbeing", "wellbeing_probability", "desirability", "explanation"})
                    CHECK_MESSAGE(gc[k] == rc[k], k);
                CHECK(gc["kb"]["opinion"] == rc["kb"]["opinion"]);
                CHECK(gc["kb"]["intention"] == rc["kb"]["intention"]);
                std::vector<int> gn, rn;
                for (const json& x : gc["kb"]["neighbours"]) gn.push_back(x["case_id"].get<int>());
                for (const json& x : rc["kb"]["neighbours"]) rn.push_back(x["case_id"].get<int>());
                CHECK(gn == rn);
                ++candidates;
            }
            ++calls;
        }
        CHECK(got["final_state"]["robot"]["missed_count"] == ref["final_state"]["timer_missed_doses"]);
        CHECK(got["final_state"]["resident"]["next_response"] == ref["final_state"]["resident_response_index"]);
    }
    CHECK(calls == 195);
    CHECK(candidates == 301);
}

TEST_CASE("run: with the facility policy and the shipped case base, every paper run has the reference's timeline") {
    if (!need_medication_reference()) return;
    for (int n = 1; n <= 24; ++n) {
        const json ref = read_json(medication_traces() / ("case" + std::to_string(n) + ".json"));
        const json got = run_case(paper_runs[n - 1].scenario, paper_runs[n - 1].character, std::nullopt);
        INFO("trace case", n, ".json");
        CHECK(got["timeline"] == ref["timeline"]);
        CHECK(got["messages"].size() == ref["messages"].size());
    }
}

TEST_CASE("run: the same inputs give byte-identical traces") {
    const json a = run_case(2, "ar", std::nullopt);
    const json b = run_case(2, "ar", std::nullopt);
    CHECK(a.dump() == b.dump());
}

TEST_CASE("table: every scenario of Table 1 with every character, in order, each run handed on, and a sink that says stop stops it") {
    auto loaded = load_run(source_dir() / "scenarios" / "table1.scenario");
    REQUIRE_MESSAGE(loaded->problems.empty(), loaded->problems);
    const scenario::RunProgram& run = *loaded->run;
    const governor::Program& program = loaded->governor->program();
    REQUIRE(run.tables.size() == 1);
    const scenario::TableDesc& table = run.tables[0];
    std::vector<std::string> seen;
    auto report = scenario::compute_table(run, program, *loaded->interpreter, 0,
                                          [&](const std::string& s, const std::string& c, const scenario::Trace&) {
                                              seen.push_back(s + "/" + c);
                                              return true;
                                          });
    REQUIRE_MESSAGE(report, error_of(report));
    CHECK(report->characters == table.characters);
    REQUIRE(report->rows.size() == table.scenarios.size());
    CHECK(seen.size() == table.scenarios.size() * table.characters.size());
    CHECK(seen.front() == run.scenarios[table.scenarios.front()].name + "/" + table.characters.front());
    for (std::size_t r = 0; r < report->rows.size(); ++r) {
        CHECK(report->rows[r].scenario == run.scenarios[table.scenarios[r]].name);
        REQUIRE(report->rows[r].cells.size() == table.characters.size());
        for (const scenario::TableReport::Cell& cell : report->rows[r].cells) {
            CHECK(cell.id.has_value());   // every run of Table 1 is one of the catalogue's behaviours
            CHECK(cell.fault.empty());
        }
    }
    CHECK(report->legend.size() == run.catalogues[table.catalogue].info.entries.size());
    CHECK(report->catalogue == run.catalogues[table.catalogue].name);
    auto again = scenario::compute_table(run, program, *loaded->interpreter, 0);   // no sink: the same table
    REQUIRE(again);
    for (std::size_t r = 0; r < report->rows.size(); ++r)
        for (std::size_t c = 0; c < report->rows[r].cells.size(); ++c) {
            CHECK(again->rows[r].cells[c].id == report->rows[r].cells[c].id);
            CHECK(again->rows[r].cells[c].timeline == report->rows[r].cells[c].timeline);
        }

    std::size_t runs = 0;
    auto stopped = scenario::compute_table(run, program, *loaded->interpreter, 0,
                                           [&](const std::string&, const std::string&, const scenario::Trace&) { return ++runs < 2; });
    REQUIRE(!stopped);
    CHECK(stopped.error().message == "stopped by the caller");
    CHECK(runs == 2);
}

}  // namespace ethos::test

namespace ethos::test {
namespace {

TEST_CASE("scenario: every blackboard `run --format json` writes goes back to `decide` unchanged, with the same decision") {
    TempDir tmp("blackboards");
    const Run run = run_ethos(source_dir(), "run scenarios/case1.scenario --format json");
    REQUIRE(run.exit_code == 0);
    const nlohmann::json trace = nlohmann::json::parse(run.output);
    std::size_t with_record = 0;
    for (const nlohmann::json& d : trace["decisions"]) {
        INFO("step ", d["step"].get<int>());
        nlohmann::json request = {{"candidates", nlohmann::json::array()}, {"blackboard", d["blackboard"]}};
        for (const nlohmann::json& c : d["candidates"]) request["candidates"].push_back(c["action"]);
        if (d["blackboard"]["reminder"].is_object()) ++with_record;   // a record, by field name
        const std::string path = tmp.write("request.json", request.dump()).string();
        const Run decided = run_ethos(source_dir(), "decide policies/facility.policy --character arw --format json --input '" + path + "'");
        REQUIRE_MESSAGE(decided.exit_code == 0, decided.output);
        const nlohmann::json answer = nlohmann::json::parse(decided.output);
        CHECK(answer["executed"] == d["executed"]);
        CHECK(answer["recommended"] == d["recommended"]);
        CHECK(answer["tie_break"] == d["tie_break"]);
    }
    CHECK(with_record > 5);
}

TEST_CASE("scenario: `ethos test --junit` writes every PASS and FAIL as a JUnit testcase, failures with their reason") {
    TempDir tmp("junit");
    const std::string xml = (tmp.path() / "report.xml").string();
    // door_night passes against tests/run/golden and fails where there is no golden file.
    // The document around its testcases, with its counts.
    auto report = [](int failures, const std::string& testcases) {
        return fmt::format("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"1\" failures=\"{0}\">\n"
                           "  <testsuite name=\"ethos test\" tests=\"1\" failures=\"{0}\">\n{1}  </testsuite>\n</testsuites>\n",
                           failures, testcases);
    };
    const Run pass = run_ethos(source_dir() / "tests" / "run", "test door_night.scenario --golden-dir golden --junit '" + xml + "'");
    CHECK(pass.exit_code == 0);
    CHECK(read_file(xml) == report(0, "    <testcase classname=\"door_night.scenario\" name=\"door_night\"/>\n"));
    const Run fail = run_ethos(source_dir() / "tests" / "run", "test door_night.scenario --golden-dir '<nowhere>' --junit '" + xml + "'");
    CHECK(fail.exit_code == 1);
    const std::string why = "there is no golden file &lt;nowhere&gt;/door_night/door_night.txt; run `ethos test --update door_night.scenario "
                            "--golden-dir '&lt;nowhere&gt;'` to write it";
    CHECK(read_file(xml) == report(1, "    <testcase classname=\"door_night.scenario\" name=\"door_night\">\n      <failure message=\"" + why +
                                          "\">" + why + "</failure>\n    </testcase>\n"));
}

}  // namespace
}  // namespace ethos::test

namespace ethos::test {
namespace {

TEST_CASE("scenario: a table written as JSON reads back as the same table, and only changed behaviours are changes") {
    const Run run = run_ethos(source_dir(), "table scenarios/table1.scenario --format json");
    REQUIRE(run.exit_code == 0);
    auto read = render::read_table_json(run.output, "table.json");
    REQUIRE_MESSAGE(read.ok(), (read.ok() ? "" : read.error().message));
    const scenario::TableReport& t = read.value();
    CHECK(render::table_json(t).dump(2) + "\n" == run.output);   // every field survives the round trip
    CHECK(t.characters == std::vector<std::string>{"a", "ar", "arw", "wr"});
    CHECK(scenario::changed_cells(t, t).empty());
    scenario::TableReport later = t;
    later.rows[3].cells[1].id = std::nullopt;   // case4 with ar: 7 -> no behaviour
    later.rows[0].cells[0].timeline = "another timeline, the same behaviour";
    const std::vector<scenario::CellChange> changes = scenario::changed_cells(t, later);
    REQUIRE(changes.size() == 1);
    CHECK(changes[0].scenario == "case4");
    CHECK(changes[0].character == "ar");
    CHECK(changes[0].before == 7);
    CHECK_FALSE(changes[0].now);
    // Characters are matched by name, in any order; one the baseline lacks (`zz`, in arw's column) is not compared.
    later.characters = {"wr", "zz", "ar", "a"};
    for (scenario::TableReport::Row& row : later.rows) std::reverse(row.cells.begin(), row.cells.end());
    const std::vector<scenario::CellChange> reordered = scenario::changed_cells(t, later);
    REQUIRE(reordered.size() == 1);
    CHECK(reordered[0].character == "ar");
}

}  // namespace
}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("scenario: goldens are keyed by the scenario file's path: two `twin`s in two folders keep two goldens") {
    TempDir tmp("twins");
    const std::string run = (source_dir() / "tests" / "run").string();
    for (const char* folder : {"early", "late"}) {
        std::filesystem::create_directories(tmp.path() / folder);
        std::ofstream(tmp.path() / folder / "twin.scenario")
            << "import \"" << run << "/door_world.scenario\";\nimport \"" << run << "/../decide/door.policy\";\n\n"
            << "scenario twin \"the same name in two folders\" {\n    world doorstep;\n    policy \"" << run
            << "/../decide/door.policy\";\n    character careful;\n    set hour = " << (folder == std::string("early") ? 8 : 22) << ";\n}\n";
    }
    const Run update = run_ethos(tmp.path(), "test early late --golden-dir g --update");
    CHECK_MESSAGE(update.exit_code == 0, update.output);
    CHECK(update.output ==
          "PASS twin (early/twin.scenario)\nPASS twin (late/twin.scenario)\nethos test: 2 passed, 0 failed; 2 golden files written\n");
    const std::string early = read_file(tmp.path() / "g" / "early" / "twin" / "twin.txt");
    const std::string late = read_file(tmp.path() / "g" / "late" / "twin" / "twin.txt");
    CHECK(early.find("hour = 8") != std::string::npos);
    CHECK(late.find("hour = 22") != std::string::npos);
    // Each is compared with its own: spoiling one golden fails only its scenario.
    std::ofstream(tmp.path() / "g" / "late" / "twin" / "twin.txt") << early;
    const Run test = run_ethos(tmp.path(), "test early late --golden-dir g -q");
    CHECK(test.exit_code == 1);
    CHECK(test.output.starts_with("FAIL twin (late/twin.scenario)\n--- g/late/twin/twin.txt\n+++ actual output\n"));
    CHECK(test.output.ends_with("ethos test: 1 passed, 1 failed\n"));
}

}  // namespace ethos::test

namespace ethos::test {
namespace {

// What `ethos init` writes, once for the tests below (each works in a copy of its own).
const std::filesystem::path& fresh_project() {
    static const TempDir dir("fresh-project");
    static const bool made = [] {
        const Run init = run_ethos(dir.path(), "init st-anne");
        REQUIRE_MESSAGE(init.exit_code == 0, init.output);
        return true;
    }();
    (void)made;
    static const std::filesystem::path home = dir.path() / "st-anne";
    return home;
}

std::string line_with(const std::string& text, const std::string& start) {
    const std::size_t at = text.find("\n" + start);
    if (at == std::string::npos) return {};
    return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

}  // namespace

TEST_CASE("names: a project's table, its runs and their goldens name the project's policy, also with --policy") {
    const std::filesystem::path& home = fresh_project();
    const Run table = run_ethos(home, "table");
    CHECK(table.exit_code == 0);
    CHECK(table.output.starts_with("The cases of the medication dilemma with the home's characters\npolicy facility.policy\n\n"));
    const Run json = run_ethos(home, "table --format json");
    CHECK(nlohmann::json::parse(json.output)["policy"] == "facility.policy");
    // The goldens `ethos init` wrote: the table's and every run's.
    CHECK(read_file(home / "golden" / "table" / "house.txt").starts_with("The cases of the medication dilemma with the home's characters\npolicy facility.policy\n"));
    CHECK(line_with(read_file(home / "golden" / "table" / "house" / "case1-arw.txt"), "policy ") == "policy       facility.policy");
    // Drawn: the SVG's header says it too.
    const Run drawn = run_ethos(home, "table --svg drawn");
    CHECK(drawn.exit_code == 0);
    CHECK(read_file(home / "drawn" / "case1-arw.svg").find(", policy facility.policy, ") != std::string::npos);
    std::filesystem::remove_all(home / "drawn");
    // Another policy of the home's, given with --policy: the one named. From a subfolder, still
    // from the project's root.
    std::filesystem::create_directories(home / "trial");
    std::filesystem::copy_file(home / "facility.policy", home / "trial" / "strict.policy");
    std::filesystem::copy_file(home / "characters.policy", home / "trial" / "characters.policy");
    std::filesystem::copy_file(home / "cases.csv", home / "trial" / "cases.csv");
    const Run other = run_ethos(home / "trial", "table --policy strict.policy");
    CHECK_MESSAGE(other.exit_code == 0, other.output);
    CHECK(other.output.starts_with("The cases of the medication dilemma with the home's characters\npolicy trial/strict.policy\n\n"));
    const Run run = run_ethos(home / "trial", "run case1 --policy strict.policy");
    CHECK(line_with(run.output, "policy ") == "policy       trial/strict.policy");
    std::filesystem::remove_all(home / "trial");
}

TEST_CASE("names: in a fresh project a shipped case runs by name (as the table runs it), by the table and --scenario, and by its path") {
    const std::filesystem::path& home = fresh_project();
    // By name: found through the table, which imports it, and run as the table runs it: with the
    // home's policy, exactly the table's golden of that cell.
    const Run by_name = run_ethos(home, "run case1 --character house");
    CHECK(by_name.exit_code == 0);
    CHECK(by_name.output == read_file(home / "golden" / "table" / "house" / "case1-house.txt"));
    const Run by_table = run_ethos(home, "run table.scenario --scenario case1 --character house");
    CHECK(by_table.output == by_name.output);
    // By the path the table imports: the shipped file, with the policy it names (the shipped one).
    const Run by_path = run_ethos(home, "run scenarios/case1.scenario --character arw");
    CHECK(by_path.exit_code == 0);
    CHECK(line_with(by_path.output, "policy ") == "policy       policies/facility.policy");
    // A scenario of the project's own, by name.
    const Run own = run_ethos(home, "run takes_medicine");
    CHECK(own.exit_code == 0);
    CHECK(own.output == read_file(home / "golden" / "scenarios" / "takes_medicine" / "takes_medicine.txt"));
}

TEST_CASE("names: a scenario name or file found nowhere, or declared twice, is an error with a did-you-mean and the places searched") {
    const std::filesystem::path& home = fresh_project();
    const Run unknown = run_ethos(home, "run case9");
    CHECK(unknown.exit_code == 2);
    CHECK(unknown.output == "case9: error[E0914]: no scenario is named `case9`\n  help: did you mean `case1`? Searched the project `st-anne` in the current "
                            "folder; the shipped data in <share/ethos>\n");
    const Run below = run_ethos(home / "scenarios", "run case9");
    CHECK(below.output == "case9: error[E0914]: no scenario is named `case9`\n  help: did you mean `case1`? Searched the project `st-anne` in ..; "
                          "the shipped data in <share/ethos>\n");
    const Run no_file = run_ethos(home, "run scenarios/case7.scenario");
    CHECK(no_file.exit_code == 2);
    CHECK(no_file.output == "scenarios/case7.scenario: error[E0916]: no such scenario file\n  help: did you mean `scenarios/case1.scenario`? Searched "
                            "the current folder; the shipped data in <share/ethos>\n");
    std::filesystem::copy_file(home / "scenarios" / "takes_medicine.scenario", home / "scenarios" / "again.scenario");
    const Run twice = run_ethos(home, "run takes_medicine");
    CHECK(twice.exit_code == 2);
    CHECK(twice.output == "takes_medicine: error[E0915]: 2 files of the project `st-anne` in the current folder declare a scenario `takes_medicine`: "
                          "scenarios/again.scenario, scenarios/takes_medicine.scenario\n"
                          "  help: name the file: ethos run scenarios/again.scenario --scenario takes_medicine\n");
    std::filesystem::remove(home / "scenarios" / "again.scenario");
    const Run both = run_ethos(home, "run case1 --scenario case2");
    CHECK(both.exit_code == 2);
    CHECK(both.output == "--scenario case2: error[E0900]: `case1` names a scenario already; give a file with --scenario, or the name alone\n");
    const Run typo = run_ethos(home, "run table.scenario --scenario cas1");
    CHECK(typo.exit_code == 2);
    CHECK(typo.output == "--scenario cas1: error[E0902]: the file has no such scenario; it declares none; it imports case1, case2, case3, case4, case5, case6\n"
                         "  help: did you mean `case1`?\n");
}

TEST_CASE("names: table --baseline names the columns and rows added or removed, and a policy that changed") {
    TempDir tmp("baseline");
    const Run now = run_ethos(source_dir(), "table scenarios/table1.scenario --format json");
    REQUIRE(now.exit_code == 0);
    nlohmann::ordered_json before = nlohmann::ordered_json::parse(now.output);
    // The baseline lacks wr's column, has a row case7 the table lacks, lacks case6, and had 1 in case1 with a.
    before["characters"].erase(3);
    for (auto& row : before["rows"]) row["cells"].erase(3);
    before["rows"].erase(5);
    nlohmann::ordered_json extra = before["rows"][0];
    extra["scenario"] = "case7";
    before["rows"].push_back(extra);
    before["rows"][0]["cells"][0]["behaviour"] = 2;
    before["policy"] = "old.policy";
    tmp.write("before.json", before.dump(2));
    const std::string base = (tmp.path() / "before.json").string();
    const Run changed = run_ethos(source_dir(), "table scenarios/table1.scenario --format csv --baseline " + base);
    CHECK(changed.exit_code == 1);
    CHECK(changed.output.ends_with(fmt::format("against {}: 1 column added (wr), 1 row added (case6), 1 row removed (case7); 1 cell of both changed:\n"
                                               "  case1 with a: 2 -> 1\n"
                                               "the baseline ran the policy old.policy, this table policies/facility.policy\n",
                                               base)));
    // Only a column removed: said, though no cell of both changed.
    nlohmann::ordered_json wider = nlohmann::ordered_json::parse(now.output);
    wider["characters"].push_back("zz");
    for (auto& row : wider["rows"]) row["cells"].push_back(row["cells"][0]);
    tmp.write("wider.json", wider.dump(2));
    const Run narrower = run_ethos(tmp.path(), "table " + (source_dir() / "scenarios" / "table1.scenario").string() + " --format csv --baseline wider.json");
    CHECK(narrower.exit_code == 1);
    CHECK(narrower.output.ends_with("against wider.json: 1 column removed (zz); no cell of both changed\n"));
    tmp.write("same.json", now.output);
    const Run same = run_ethos(tmp.path(), "table " + (source_dir() / "scenarios" / "table1.scenario").string() + " --format csv --baseline same.json");
    CHECK(same.exit_code == 0);
    CHECK(same.output.ends_with("no cell changed against same.json\n"));
}

}  // namespace ethos::test

namespace ethos::test {
namespace {

TEST_CASE("scenario: `end` stops the run at once, in its step, and the trace keeps who ended it, why and where") {
    auto loaded = load_run(source_dir() / "tests" / "run" / "end_world.scenario");
    REQUIRE_MESSAGE(loaded->problems.empty(), loaded->problems);
    const auto run_named = [&](const std::string& name) {
        std::uint32_t index = 0;
        while (index < loaded->run->scenarios.size() && loaded->run->scenarios[index].name != name) ++index;
        REQUIRE(index < loaded->run->scenarios.size());
        auto setup = loaded->interpreter->setup(index, std::nullopt);
        REQUIRE(setup);
        return loaded->interpreter->run(setup.value());
    };
    const scenario::Trace reached = run_named("reached");
    REQUIRE(reached.ended);
    CHECK_FALSE(reached.fault);
    CHECK(reached.ended->reason == "reached room 3 at step 3");
    CHECK(reached.ended->step == 3);
    CHECK(reached.agents[reached.ended->agent].name == "robot");
    CHECK(reached.steps_run == 3);
    CHECK(reached.step_limit == 10);
    CHECK(reached.decisions.size() == 1);
    CHECK(reached.final_state[1][0].value.integer == 2);   // the resident did not act in step 3

    const scenario::Trace limit = run_named("out_of_reach");
    CHECK_FALSE(limit.ended);
    CHECK(limit.steps_run == 10);
    CHECK(limit.decisions.empty());
}

}  // namespace
}  // namespace ethos::test
