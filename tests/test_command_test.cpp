// `ethos test` as CI runs it (docs/testing.md): a file that does not load is an error in the tally
// and the JUnit file; golden files no test uses are named and pruned; decision tests written from a
// decision-log line pass, and fail when the policy changes the decision; --coverage names what the
// suite never reached. The command's exact texts for single files are goldens in tests/run
// (test_*.args).
#include <doctest/doctest.h>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "golden.hpp"
#include "support/temp_dir.hpp"

namespace ethos::test {
namespace {

namespace fs = std::filesystem;

std::string replaced(std::string text, const std::string& what, const std::string& with) {
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + with.size())) text.replace(at, what.size(), with);
    return text;
}

// A scenario of the door dilemma at `hour`, in a file of its own.
std::string door_scenario(const std::string& name, int hour) {
    const std::string run = (source_dir() / "tests" / "run").string();
    return fmt::format("import \"{0}/door_world.scenario\";\nimport \"{0}/../decide/door.policy\";\n\nscenario {1} \"the door at {2}\" {{\n"
                       "    world doorstep;\n    policy \"{0}/../decide/door.policy\";\n    character careful;\n    set hour = {2};\n}}\n",
                       run, name, hour);
}

TEST_CASE("test: a scenario that does not load is an error of its own, in the tally and the JUnit file, and the others still run") {
    TempDir tmp("load-error");
    const std::string xml = (tmp.path() / "report.xml").string();
    const Run run = run_ethos(source_dir() / "tests" / "run", "test test_load_error.scenario door_night.scenario --golden-dir golden --junit '" + xml + "'");
    CHECK(run.exit_code == 2);
    CHECK(run.output.ends_with("ERROR load (test_load_error.scenario)\nPASS door_night (door_night.scenario)\nethos test: 1 passed, 0 failed, 1 error\n"));
    const std::string report = read_file(xml);
    CHECK(report.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"2\" failures=\"0\" errors=\"1\">\n"
                             "  <testsuite name=\"ethos test\" tests=\"2\" failures=\"0\" errors=\"1\">\n"
                             "    <testcase classname=\"test_load_error.scenario\" name=\"load\">\n      <error message=\"test_load_error.scenario:7:"));
    CHECK(report.find("world nowhere;") != std::string::npos);   // the diagnostic's text, with its source line
    CHECK(report.ends_with("</error>\n    </testcase>\n    <testcase classname=\"door_night.scenario\" name=\"door_night\"/>\n  </testsuite>\n</testsuites>\n"));
    // A PATH that does not exist is one too.
    const Run missing = run_ethos(source_dir() / "tests" / "run", "test nope.scenario --golden-dir golden --junit '" + xml + "'");
    CHECK(missing.exit_code == 2);
    CHECK(read_file(xml) == "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"1\" failures=\"0\" errors=\"1\">\n"
                            "  <testsuite name=\"ethos test\" tests=\"1\" failures=\"0\" errors=\"1\">\n"
                            "    <testcase classname=\"nope.scenario\" name=\"load\">\n      <error message=\"nope.scenario: error[E0904]: no such file or folder\">"
                            "nope.scenario: error[E0904]: no such file or folder\n</error>\n    </testcase>\n  </testsuite>\n</testsuites>\n");
}

TEST_CASE("test: golden files no test uses are named, and --prune removes them and only them") {
    TempDir tmp("orphans");
    fs::create_directories(tmp.path() / "s");
    tmp.write("s/early.scenario", door_scenario("early", 8));
    tmp.write("s/late.scenario", door_scenario("late", 22));
    const Run update = run_ethos(tmp.path(), "test s --golden-dir g --update -q");
    REQUIRE_MESSAGE(update.exit_code == 0, update.output);
    // A scenario renamed in its file leaves its golden behind; a file beside the goldens that is not one stays.
    fs::copy_file(tmp.path() / "g/s/late/late.txt", tmp.path() / "g/s/late/later.txt");
    tmp.write("g/s/late/notes.md", "why these goldens\n");
    const Run test = run_ethos(tmp.path(), "test s --golden-dir g -q");
    CHECK(test.exit_code == 0);
    CHECK(test.output == "warning: the golden file g/s/late/later.txt is used by no test; `ethos test --prune s --golden-dir g` removes it\n"
                         "ethos test: 2 passed, 0 failed\n");
    // Only the folders of the files given are judged: early's run alone says nothing of late's.
    const Run one = run_ethos(tmp.path(), "test s/early.scenario --golden-dir g -q");
    CHECK(one.output == "ethos test: 1 passed, 0 failed\n");
    // -k leaves tests out: nothing is judged, and nothing may be pruned.
    const Run selected = run_ethos(tmp.path(), "test s --golden-dir g -k late --prune");
    CHECK(selected.exit_code == 2);
    CHECK(selected.output == "ethos test --prune: error[E0900]: -k runs only some tests, so which golden files are unused is unknown\n  help: prune without -k\n");
    const Run prune = run_ethos(tmp.path(), "test s --golden-dir g -q --prune");
    CHECK(prune.exit_code == 0);
    CHECK(prune.output == "removed g/s/late/later.txt: no test uses it\nethos test: 2 passed, 0 failed; 1 unused golden file removed\n");
    CHECK_FALSE(fs::exists(tmp.path() / "g/s/late/later.txt"));
    CHECK(fs::exists(tmp.path() / "g/s/late/late.txt"));
    CHECK(fs::exists(tmp.path() / "g/s/late/notes.md"));
    CHECK(fs::exists(tmp.path() / "g/s/early/early.txt"));
}

TEST_CASE("test: in a project, the whole golden folder is judged: a removed scenario's goldens are named and pruned with their folder") {
    TempDir tmp("orphans-project");
    fs::create_directories(tmp.path() / "s");
    tmp.write("ethos.toml", "scenarios = [\"s\"]\ngolden = \"g\"\n");
    tmp.write("s/early.scenario", door_scenario("early", 8));
    tmp.write("s/late.scenario", door_scenario("late", 22));
    const Run update = run_ethos(tmp.path(), "test --update -q");
    REQUIRE_MESSAGE(update.exit_code == 0, update.output);
    fs::remove(tmp.path() / "s/late.scenario");
    const Run test = run_ethos(tmp.path(), "test -q");
    CHECK(test.exit_code == 0);
    CHECK(test.output == "warning: the golden file g/s/late/late.txt is used by no test; `ethos test --prune` removes it\nethos test: 1 passed, 0 failed\n");
    const Run prune = run_ethos(tmp.path(), "test -q --prune");
    CHECK(prune.output == "removed g/s/late/late.txt: no test uses it\nethos test: 1 passed, 0 failed; 1 unused golden file removed\n");
    CHECK_FALSE(fs::exists(tmp.path() / "g/s/late"));   // the folder it left empty
    CHECK(fs::exists(tmp.path() / "g/s/early/early.txt"));
    CHECK(run_ethos(tmp.path(), "test -q").output == "ethos test: 1 passed, 0 failed\n");
    // Outside any project the suite is the shipped example's, whose goldens --prune never touches.
    TempDir outside("orphans-outside");
    const Run shipped = run_ethos(outside.path(), "test --prune");
    CHECK(shipped.exit_code == 2);
    CHECK(shipped.output == "ethos test: error[E0904]: --prune would remove golden files of the shipped example in <share/ethos>/tests/golden\n"
                            "  help: run it in your own project (docs/projects.md), or name the folder with --golden-dir\n");
}

// A decision-log line as `ethos serve --decision-log` writes it (docs/serve.md), by hand: the door
// policy's careful robot, a stranger at 23:00 asking to be let in.
std::string logged_line() {
    const Run decided = run_ethos(source_dir() / "tests" / "decide", "decide door.policy --input stranger_at_night.json --character careful --format json");
    REQUIRE(decided.exit_code == 0);
    const nlohmann::ordered_json decision = nlohmann::ordered_json::parse(decided.output);
    nlohmann::ordered_json line;
    line["time"] = "2026-12-24T18:40:00.123Z";
    line["client"] = "unix#3";
    line["governor"] = "door";
    line["digest"] = "0f3c";
    line["request"] = {{"character", "careful"}, {"candidates", {"open_door", "keep_closed", "ask_resident"}},
                       {"blackboard", {{"visitor", "stranger"}, {"hour", 23}, {"asked_to_open", true}}}};
    line["executed"] = decision["executed"];
    line["recommended"] = decision["recommended"];
    line["decision"] = decision;
    return line.dump();
}

TEST_CASE("test: a decision test recorded from a logged decision passes, and fails when the policy changes the decision") {
    TempDir tmp("decisions");
    const fs::path decide = source_dir() / "tests" / "decide";
    fs::copy_file(decide / "door_cases.csv", tmp.path() / "door_cases.csv");
    const std::string policy = read_file(decide / "door.policy");
    tmp.write("door.policy", policy);
    tmp.write("decisions.log", logged_line() + "\n" + logged_line() + "\n");
    const Run recorded = run_ethos(tmp.path(), "test --record decisions.log:2");
    REQUIRE_MESSAGE(recorded.exit_code == 0, recorded.output);
    CHECK(recorded.output == "{\n  \"governor\": \"door\",\n  \"tests\": [\n    {\n      \"name\": \"decisions.log:2 (2026-12-24T18:40:00.123Z)\",\n"
                             "      \"request\": {\n        \"character\": \"careful\",\n        \"candidates\": [\n          \"open_door\",\n"
                             "          \"keep_closed\",\n          \"ask_resident\"\n        ],\n        \"blackboard\": {\n          \"visitor\": \"stranger\",\n"
                             "          \"hour\": 23,\n          \"asked_to_open\": true\n        }\n      },\n      \"expect\": {\n"
                             "        \"executed\": \"keep_closed\",\n        \"recommended\": [\n          \"keep_closed\"\n        ]\n      }\n    }\n  ]\n}\n");
    // The file names no policy: the test decides with the one given (in a project, the project's).
    tmp.write("night.decisions", recorded.output);
    const Run pass = run_ethos(tmp.path(), "test night.decisions --policy door.policy --golden-dir g");
    CHECK(pass.exit_code == 0);
    CHECK(pass.output == "PASS decisions.log:2 (2026-12-24T18:40:00.123Z) (night.decisions)\nethos test: 1 passed, 0 failed\n");
    // Rule 1 now forbids keeping a stranger out at night: the robot decides otherwise.
    const std::string from = "when visitor == Visitor.stranger and (hour < 7 or hour >= 21);\n    forbid open_door;";
    REQUIRE(policy.find(from) != std::string::npos);
    tmp.write("door.policy", replaced(policy, from, "when visitor == Visitor.stranger and (hour < 7 or hour >= 21);\n    forbid keep_closed;"));
    const Run fail = run_ethos(tmp.path(), "test night.decisions --policy door.policy --golden-dir g");
    CHECK(fail.exit_code == 1);
    CHECK(fail.output == "FAIL decisions.log:2 (2026-12-24T18:40:00.123Z) (night.decisions)\n"
                         "  night.decisions:6: executed: expected \"keep_closed\", actual \"open_door\"\n"
                         "  night.decisions:6: recommended: expected [\"keep_closed\"], actual [\"open_door\",\"keep_closed\"]\n"
                         "ethos test: 0 passed, 1 failed\n");
    // Every line of the log, when no line is named: one test each.
    const Run all = run_ethos(tmp.path(), "test --record decisions.log");
    CHECK(nlohmann::json::parse(all.output)["tests"].size() == 2);
}

TEST_CASE("test: a decision test file that names no policy, with no project or shipped example to give one, is E0936") {
    TempDir tmp("decisions-no-policy");
    fs::create_directories(tmp.path() / "bin");
    const fs::path binary = tmp.path() / "bin" / "ethos";
    fs::copy_file(ethos_binary(), binary);   // no share/ethos beside it
    tmp.write("x.decisions", "{\"tests\": []}\n");
    const Run run = run_binary(binary, tmp.path(), "test x.decisions --golden-dir g");
    CHECK(run.exit_code == 2);
    CHECK(run.output == "x.decisions: error[E0936]: the file names no \"policy\", and there is no project policy to decide with\n"
                        "  help: name one (\"policy\": a path from the file's folder), or give --policy\nERROR load (x.decisions)\n"
                        "ethos test: 0 passed, 0 failed, 1 error\n");
}

TEST_CASE("test: --coverage names the rule that no scenario makes fire once the scenario that did is removed, with its file:line") {
    TempDir tmp("coverage");
    fs::create_directories(tmp.path() / "s");
    tmp.write("s/noon.scenario", door_scenario("noon", 12));
    tmp.write("s/late.scenario", door_scenario("late", 22));   // a stranger knocks at night: rule 1 fires
    const std::string rule1 = fmt::format("  {}:36:1: rule 1 never fired\n", (source_dir() / "tests" / "decide" / "door.policy").string());
    const std::string json = (tmp.path() / "coverage.json").string();
    const Run both = run_ethos(tmp.path(), "test s --golden-dir g --update -q --coverage --coverage-json '" + json + "'");
    REQUIRE_MESSAGE(both.exit_code == 0, both.output);
    CHECK(both.output.find(rule1) == std::string::npos);
    CHECK(both.output.find(":41:1: rule 2 never fired\n") != std::string::npos);   // no resident asks, in either
    fs::remove(tmp.path() / "s/late.scenario");
    const Run day = run_ethos(tmp.path(), "test s --golden-dir g -q --coverage --coverage-json '" + json + "'");
    CHECK(day.exit_code == 0);
    CHECK_MESSAGE(day.output.find(rule1) != std::string::npos, day.output);
    const nlohmann::json report = nlohmann::json::parse(read_file(json));
    CHECK(report["rules"]["total"] == 2);
    CHECK(report["rules"]["reached"] == 0);
    CHECK(report["rules"]["unreached"][0]["line"] == 36);
    CHECK(report["rules"]["unreached"][0]["what"] == "rule 1");
    CHECK(report["cases"]["total"].get<int>() > report["cases"]["reached"].get<int>());
    CHECK(report["branches"]["total"].get<int>() > report["branches"]["reached"].get<int>());
}

}  // namespace
}  // namespace ethos::test
