// Limits that hold under attack (issue 6): the ones too large to keep as fixture files, built in
// a temporary folder and run through the command line. Each is a clear, positioned error with
// exit code 2, never a stack overflow or an exhausted memory. (The smaller limits are golden
// files: nesting depth in tests/diagnostics/nested_parens_100.policy, definition depth in
// long_def_chain.policy, step counts in tests/run/steps_*.args, the case count in knowledge_test.)
#include <doctest/doctest.h>

#include <fstream>

#include <fmt/format.h>

#include "golden.hpp"
#include "grammar/parser.hpp"

namespace ethos::test {
namespace {

namespace fs = std::filesystem;

struct Folder {
    fs::path path;
    explicit Folder(const std::string& name) : path(fs::temp_directory_path() / ("ethos_limits_" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path / name, std::ios::binary) << text; }
};

// A valid policy file of exactly `bytes` bytes: comment lines.
std::string comments(std::size_t bytes) {
    const std::string line = "// " + std::string(76, 'x') + "\n";
    std::string text;
    text.reserve(bytes);
    while (text.size() + line.size() <= bytes) text += line;
    text += std::string(bytes - text.size(), '\n');
    return text;
}

}  // namespace

TEST_CASE("limits: the files of one program may hold 8 MiB together") {
    Folder dir("program_bytes");
    for (const char* name : {"a.policy", "b.policy", "c.policy"}) dir.write(name, comments(3u << 20));
    dir.write("root.policy", "import \"a.policy\";\nimport \"b.policy\";\nimport \"c.policy\";\n");
    const Run r = run_ethos(dir.path, "check root.policy");
    CHECK(r.exit_code == 2);
    CHECK(r.output == fmt::format("root.policy:3:8: error[E0205]: cannot read `c.policy`: with its 3145728 bytes the program's files "
                                  "would hold 9437241 bytes together; the limit is 8388608 bytes (8 MiB)\n"
                                  "    3 | import \"c.policy\";\n"
                                  "      |        ^^^^^^^^^^\n"
                                  "  help: a policy with its imports is normally a few kilobytes\n"
                                  "ethos: 1 error and 0 warnings checking 1 file\n"));
}

TEST_CASE("limits: the parser refuses a text over 4 MiB however it was read (E0001)") {
    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t file = sources.add("big.policy", comments((4u << 20) + 1));
    CHECK_FALSE(parse_module(sources, file, diags));
    std::string text;
    for (const auto& d : diags.sorted(sources)) text += render_text(d, sources);
    CHECK(text == "big.policy: error[E0001]: file is 4194305 bytes; the limit is 4194304 bytes (4 MiB)\n");
}

TEST_CASE("limits: a program may have at most 256 files") {
    Folder dir("modules");
    std::string root;
    for (int i = 1; i <= 256; ++i) {
        dir.write(fmt::format("m{}.policy", i), fmt::format("def d{}: number = {};\n", i, i));
        root += fmt::format("import \"m{}.policy\";\n", i);
    }
    dir.write("root.policy", root);
    const Run r = run_ethos(dir.path, "check root.policy");
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("root.policy:256:8: error[E0204]: a program may have at most 256 files\n") == 0);
}

TEST_CASE("limits: a 4 MiB file of definitions is checked in bounded time and memory") {
    Folder dir("definitions");
    std::string text;
    for (int i = 0; text.size() < (4u << 20) - 64; ++i) text += fmt::format("def d{}: number = {};\n", i, i);
    dir.write("many.policy", text);
    const Run r = run_ethos(dir.path, "check many.policy");
    CHECK(r.exit_code == 0);   // unused definitions are not warned about in a root policy file
}

}  // namespace ethos::test
