// Golden tests of the exact text of every diagnostic: each bad input under tests/diagnostics/ is
// checked by the real `ethos check`, and its output and exit code must equal `<input>.golden`.
// Files whose names start with `_` are only imported by others. The goldens are rewritten only by
// `tools/update-goldens`.
#include <doctest/doctest.h>

#include <unistd.h>

#include "golden.hpp"

namespace ethos::test {
namespace {

void check_goldens(const std::filesystem::path& dir, const std::vector<std::string>& suffixes, const std::string& command,
                   std::size_t at_least) {
    std::size_t seen = 0;
    for (const auto& input : files_with(dir, suffixes)) {
        if (input.filename().string().starts_with("_")) continue;
        const std::filesystem::path golden = input.string() + ".golden";
        const std::string args = command == "args" ? read_file(input) : command + " '" + input.filename().string() + "'";
        std::string trimmed = args;
        while (!trimmed.empty() && (trimmed.back() == '\n' || trimmed.back() == '\r')) trimmed.pop_back();
        const Run run = run_ethos(input.parent_path(), trimmed);
        const std::string actual = run.output + "[exit " + std::to_string(run.exit_code) + "]\n";
        INFO("input: ", input.string());
        REQUIRE_MESSAGE(std::filesystem::exists(golden), "no golden file; run tools/update-goldens");
        const std::string expected = read_file(golden);
        CHECK_MESSAGE(actual == expected, "golden mismatch:\n", line_diff(expected, actual));
        ++seen;
    }
    CHECK(seen >= at_least);
}

}  // namespace

TEST_CASE("diagnostics: every bad policy or scenario gives its golden message and exit code") {
    check_goldens(source_dir() / "tests" / "diagnostics", {".policy", ".scenario"}, "check", 40);
}

TEST_CASE("diagnostics: the command line rejects bad usage with a clear message") {
    check_goldens(source_dir() / "tests" / "cli", {".args"}, "args", 8);
}

TEST_CASE("decide: decisions and bad blackboards give their golden output and exit code") {
    check_goldens(source_dir() / "tests" / "decide", {".args"}, "args", 12);
}

TEST_CASE("run, table and test: scenario runs, faults and bad flags give their golden output and exit code") {
    check_goldens(source_dir() / "tests" / "run", {".args"}, "args", 30);
}

TEST_CASE("projects: bad project files, missing defaults and the import path give their golden output and exit code") {
    check_goldens(source_dir() / "tests" / "projects", {".args"}, "args", 8);
}

TEST_CASE("projects: outside any project, with no shipped example beside the binary, a command without FILE says where it looked") {
    // A copy of the binary has no share/ethos beside it; a fresh folder under /tmp has no project.
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ethos-no-project-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir / "bin");
    const std::filesystem::path binary = dir / "bin" / "ethos";
    std::filesystem::copy_file(ethos_binary(), binary);
    const std::vector<std::pair<std::string, std::string>> commands = {
        {"table", "FILE"}, {"tune", "FILE"}, {"lint", "FILE"}, {"sweep --step 5", "FILE"}, {"check", "FILE"},
        {"test", "PATH"}, {"decide --input x.json", "POLICY"}};
    for (const auto& entry : commands) {
        const std::string& command = entry.first;   // not a structured binding: clang 14 cannot capture one in INFO
        const std::string& what = entry.second;
        const Run run = run_binary(binary, dir, command);
        INFO(command, ": ", run.output);
        CHECK(run.exit_code == 2);
        const std::string name = command.substr(0, command.find(' '));
        CHECK(run.output.starts_with("ethos " + name + ": error[E0903]: no " + what + " given, and no project here: there is no ethos.toml in " + dir.string() +
                                     " or a folder above it, and no shipped example at "));
        CHECK(run.output.ends_with("  help: give the " + what + ", or run in a project (docs/projects.md)\n"));
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("diagnostics: --error-format json gives the same diagnostics as data") {
    const auto dir = source_dir() / "tests" / "diagnostics";
    const Run run = run_ethos(dir, "check --error-format json unknown_name.policy");
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("\"code\": \"E0300\"") != std::string::npos);
    CHECK(run.output.find("\"line\": ") != std::string::npos);
    CHECK(run.output.find("\"message\": \"unknown name") != std::string::npos);
}

}  // namespace ethos::test
