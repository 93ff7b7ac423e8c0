// Helpers shared by the golden tests: running the CLI, reading files, a readable diff.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ethos::test {

struct Run {
    std::string output;  // stdout and stderr, interleaved as printed
    int exit_code = -1;
};

// Runs `ethos ARGS` in directory `dir` through the shell. The build tree's share/ethos, which
// the import path ends with, is written `<share/ethos>` in the output: goldens hold no path of the
// machine (tools/update-goldens writes them the same way).
Run run_ethos(const std::filesystem::path& dir, const std::string& args);
// The same with another ethos binary (a copy of the built one, moved away from its share/ethos).
Run run_binary(const std::filesystem::path& binary, const std::filesystem::path& dir, const std::string& args);
std::filesystem::path ethos_binary();

std::string read_file(const std::filesystem::path& path);

// Every file under `dir` (recursively) whose name ends with one of `suffixes`, sorted.
std::vector<std::filesystem::path> files_with(const std::filesystem::path& dir, const std::vector<std::string>& suffixes);

// A line diff of two texts, for failure messages.
std::string line_diff(const std::string& expected, const std::string& actual);

// A result's error message, or "" when it holds a value. doctest builds a *_MESSAGE's message even
// when the check passes (`-s` prints it), so the message must not ask a value for its error.
template <typename R>
std::string error_of(const R& r) {
    return r.ok() ? std::string() : r.error().message;
}

std::filesystem::path source_dir();

}  // namespace ethos::test
