// A broken policy through the API: Policy::load gives no value and the language's problems, each
// with its code, file, line, column and message, for sources given as text and for files on disk.
#include "support.hpp"

namespace ethos::api_test {
namespace {

Loaded<Policy> load_text(std::vector<Source> sources) { return Policy::load(std::move(sources)); }

const Problem& only_problem(const Loaded<Policy>& loaded) {
    REQUIRE_FALSE(loaded.ok());
    REQUIRE_MESSAGE(loaded.problems.size() == 1, loaded.text());
    CHECK(loaded.unlisted == 0);
    return loaded.problems.front();
}

}  // namespace

TEST_CASE("api: a type error in a policy given as text is an E0371 at its place") {
    const Loaded<Policy> loaded = load_text({{"mem/bad.policy",
                                              "traits { wellbeing: number in [0, 10]; }\n"
                                              "input took_meds: bool;\n"
                                              "def score: int = took_meds + 1;\n"}});
    const Problem& p = only_problem(loaded);
    CHECK(p.severity == Severity::error);
    CHECK(p.code == "E0371");
    CHECK(p.at.file == "mem/bad.policy");
    CHECK(p.at.line == 3);
    CHECK(p.at.column == 18);
    CHECK(p.at.end_line == 3);
    CHECK(p.at.end_column == 27);
    CHECK(p.message == "the left operand of `+` must be a number, but this is bool");
    CHECK(p.text ==
          "mem/bad.policy:3:18: error[E0371]: the left operand of `+` must be a number, but this is bool\n"
          "    3 | def score: int = took_meds + 1;\n"
          "      |                  ^^^^^^^^^\n");
    CHECK(loaded.text() == p.text);
}

TEST_CASE("api: an unknown name is an E0300 with its did-you-mean help") {
    const Loaded<Policy> loaded = load_text({{"mem/typo.policy",
                                              "input wellbeing_score: number;\n"
                                              "def doubled: number = wellbeng_score * 2.0;\n"}});
    const Problem& p = only_problem(loaded);
    CHECK(p.code == "E0300");
    CHECK(p.at.file == "mem/typo.policy");
    CHECK(p.at.line == 2);
    CHECK(p.at.column == 23);
    CHECK(p.message == "unknown name `wellbeng_score`");
    CHECK(p.help == "did you mean `wellbeing_score`?");
    CHECK(p.text.find("  help: did you mean `wellbeing_score`?\n") != std::string::npos);
}

TEST_CASE("api: an error in an imported source is placed in that source, named relative to its importer") {
    const Loaded<Policy> loaded = load_text({
        {"mem/root.policy", "import \"lib/types.policy\";\ninput missed: int;\n"},
        {"mem/lib/types.policy", "// a library\ninput took_meds: bool;\ndef score: int = took_meds + 1;\n"},
    });
    const Problem& p = only_problem(loaded);
    CHECK(p.code == "E0371");
    CHECK(p.at.file == "mem/lib/types.policy");
    CHECK(p.at.line == 3);
    CHECK(p.at.column == 18);
}

TEST_CASE("api: a missing import is an E0201 at the import's path") {
    const Loaded<Policy> loaded = load_text({{"mem/root.policy", "import \"lib/nothere.policy\";\ninput missed: int;\n"}});
    const Problem& p = only_problem(loaded);
    CHECK(p.code == "E0201");
    CHECK(p.at.file == "mem/root.policy");
    CHECK(p.at.line == 1);
    CHECK(p.at.column == 8);
    CHECK(p.at.end_column == 28);
    // The path resolved against the importer, as a file named on disk would be.
    CHECK(p.message == "cannot read `mem/lib/nothere.policy`: no such file");
}

TEST_CASE("api: a policy file that does not exist is an E0200 without a line") {
    const std::filesystem::path missing = source_dir() / "policies" / "no_such.policy";
    const Loaded<Policy> loaded = Policy::load(missing);
    const Problem& p = only_problem(loaded);
    CHECK(p.code == "E0200");
    CHECK(p.at.file == missing.string());
    CHECK(p.at.line == 0);
    CHECK(p.at.column == 0);
    CHECK(p.message == "cannot read `" + missing.string() + "`: no such file");
}

TEST_CASE("api: no source at all, and sources without a governor, are load problems without a code") {
    const Loaded<Policy> none = Policy::load(std::vector<Source>{});
    const Problem& p = only_problem(none);
    CHECK(p.code.empty());
    CHECK(p.message == "no source was given: the first source is the policy's root");

    const Loaded<Policy> idle = load_text({{"mem/idle.policy", "input missed: int;\n"}});
    const Problem& q = only_problem(idle);
    CHECK(q.code.empty());
    CHECK(q.at.file == "mem/idle.policy");
    CHECK(q.message == "the program declares no governor");
}

TEST_CASE("api: several errors come back in file and position order") {
    const Loaded<Policy> loaded = load_text({{"mem/two.policy",
                                              "input took_meds: bool;\n"
                                              "def a: int = nothing_here;\n"
                                              "def b: int = took_meds + 1;\n"}});
    REQUIRE_FALSE(loaded.ok());
    REQUIRE_MESSAGE(loaded.problems.size() == 2, loaded.text());
    CHECK(loaded.problems[0].code == "E0300");
    CHECK(loaded.problems[0].at.line == 2);
    CHECK(loaded.problems[1].code == "E0371");
    CHECK(loaded.problems[1].at.line == 3);
    CHECK(loaded.text() == loaded.problems[0].text + loaded.problems[1].text);
}

}  // namespace ethos::api_test
