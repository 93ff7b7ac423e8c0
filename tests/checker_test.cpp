// The checker on whole programs: the shipped files pass, and what it learns is right.
#include <doctest/doctest.h>

#include "engine/checker/program.hpp"
#include "golden.hpp"

namespace ethos::test {
namespace {

struct Checked {
    std::string diagnostics;
    std::size_t errors = 0;
    std::string dump;
};

Checked check_file(const std::filesystem::path& path) {
    SourceSet sources;
    Diagnostics diags;
    check::Program program = check::load_program(sources, path.string(), {ETHOS_STDLIB_DIR}, diags);
    Checked out;
    if (!program.modules.empty()) {
        auto checked = check::check_program(std::move(program), sources, {}, diags);
        out.dump = check::dump_checked(checked, sources);
    }
    for (const auto& d : diags.sorted(sources)) out.diagnostics += render_text(d, sources);
    out.errors = diags.error_count();
    return out;
}

}  // namespace

TEST_CASE("checker: every shipped policy and scenario passes `ethos check` without a warning") {
    std::size_t seen = 0;
    for (const char* dir : {"stdlib", "policies", "scenarios"})
        for (const auto& f : files_with(source_dir() / dir, {".policy", ".scenario"})) {
            INFO("file: ", f.string());
            const Checked c = check_file(f);
            CHECK_MESSAGE(c.diagnostics.empty(), c.diagnostics);
            ++seen;
        }
    CHECK(seen >= 14);
}

TEST_CASE("checker: the CLI's `check` passes on every shipped file at once") {
    const Run run = run_ethos(source_dir(), "check stdlib/psrb.policy policies/*.policy policies/medication/*.policy scenarios/*.scenario");
    CHECK_MESSAGE(run.exit_code == 0, run.output);
    CHECK(run.output.empty());
}

TEST_CASE("checker: definitions are known to depend on the candidate, the blackboard or the character") {
    const Checked c = check_file(source_dir() / "tests" / "checker" / "dependencies.policy");
    CHECK_MESSAGE(c.errors == 0, c.diagnostics);
    CHECK(c.dump.find("def per_decision: number [depends on blackboard]") != std::string::npos);
    CHECK(c.dump.find("def per_candidate: number [depends on candidate, blackboard]") != std::string::npos);
    CHECK(c.dump.find("def threshold: number [depends on character]") != std::string::npos);
    CHECK(c.dump.find("const limit: int  @") != std::string::npos);
}

TEST_CASE("checker: `dump --stage checked` and `dump --stage ast` print the stages") {
    const auto dir = source_dir() / "tests" / "checker";
    const Run checked = run_ethos(dir, "dump --stage checked dependencies.policy");
    CHECK(checked.exit_code == 0);
    CHECK(checked.output.find("input missed: int [depends on blackboard]  @dependencies.policy:") != std::string::npos);
    const Run ast = run_ethos(dir, "dump --stage ast dependencies.policy");
    CHECK(ast.exit_code == 0);
    CHECK(ast.output.find("(input@") != std::string::npos);
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("checker: every diagnostic code in the sources is documented in docs/diagnostics.md") {
    const std::string doc = read_file(source_dir() / "docs" / "diagnostics.md");
    std::size_t codes = 0;
    for (const char* dir : {"grammar", "engine"})
        for (const auto& f : files_with(source_dir() / dir, {".cpp"})) {
            const std::string text = read_file(f);
            for (std::size_t i = text.find("\"E0"); i != std::string::npos; i = text.find("\"E0", i + 1)) {
                const std::string code = text.substr(i + 1, 5);
                INFO("code ", code, " in ", f.string());
                CHECK(doc.find("| " + code + " |") != std::string::npos);
                ++codes;
            }
        }
    CHECK(codes > 100);
}

}  // namespace ethos::test
