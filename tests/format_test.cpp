// The formatter: goldens of the canonical layout, idempotence, and that formatting never changes
// meaning (the re-parsed tree equals the original) for every file the project ships.
#include <doctest/doctest.h>

#include "golden.hpp"
#include "grammar/formatter.hpp"
#include "grammar/parser.hpp"

namespace ethos::test {
namespace {

struct Formatted {
    bool parsed = false;
    std::string text;
    std::string tree;  // the AST without positions
};

Formatted format_text(const std::string& name, const std::string& text) {
    SourceSet sources;
    Diagnostics diags;
    const auto file = sources.add(name, text);
    auto module = parse_module(sources, file, diags);
    if (!module) return {};
    return {true, format_module(*module, sources), dump_ast(*module, sources, false)};
}

}  // namespace

TEST_CASE("format: goldens of the canonical layout") {
    std::size_t seen = 0;
    for (const auto& input : files_with(source_dir() / "tests" / "format", {".policy", ".scenario"})) {
        INFO("input: ", input.string());
        const Formatted f = format_text(input.string(), read_file(input));
        REQUIRE(f.parsed);
        const std::string expected = read_file(input.string() + ".fmt.golden");
        CHECK_MESSAGE(f.text == expected, "golden mismatch:\n", line_diff(expected, f.text));
        ++seen;
    }
    CHECK(seen >= 5);
}

TEST_CASE("format: formatting is idempotent and keeps the meaning of every shipped and test file") {
    std::vector<std::filesystem::path> files;
    for (const char* dir : {"stdlib", "policies", "scenarios", "tests/format", "tests/diagnostics"})
        for (auto& f : files_with(source_dir() / dir, {".policy", ".scenario"})) files.push_back(f);
    std::size_t parsed = 0;
    for (const auto& input : files) {
        INFO("input: ", input.string());
        const Formatted once = format_text(input.string(), read_file(input));
        if (!once.parsed) continue;  // a syntax-error fixture
        const Formatted twice = format_text("formatted", once.text);
        REQUIRE(twice.parsed);
        CHECK(twice.text == once.text);
        CHECK_MESSAGE(twice.tree == once.tree, "meaning changed:\n", line_diff(once.tree, twice.tree));
        ++parsed;
    }
    CHECK(parsed >= 14);
}

TEST_CASE("format: comments survive, each before the item it preceded or after it on its line") {
    const Formatted f = format_text("c.policy", "// head\n\ndef a = 1;   // trailing\n// before b\ndef b = a +   // inside\n  2;\n// tail\n");
    REQUIRE(f.parsed);
    CHECK(f.text == "// head\n\ndef a = 1; // trailing\n// before b\ndef b = a + 2;\n// inside\n// tail\n");
}

TEST_CASE("format: parentheses appear exactly where precedence needs them") {
    const Formatted f = format_text("p.policy", "def x = (a - (b - c)) * ((d)) + -(e * f) - (if p then 1 else 2) == 1 and not (q and (r or s));\n");
    REQUIRE(f.parsed);
    CHECK(f.text == "def x = (a - (b - c)) * d + -(e * f) - (if p then 1 else 2) == 1 and not (q and (r or s));\n");
}

TEST_CASE("format: CRLF line endings and a byte-order mark are normalised") {
    const Formatted f = format_text("crlf.policy", "\xEF\xBB\xBF" "def a = 1;\r\n\r\ndef b = 2;\r\n");
    REQUIRE(f.parsed);
    CHECK(f.text == "def a = 1;\n\ndef b = 2;\n");
}

TEST_CASE("format: `ethos fmt --check` fails on an unformatted file and `fmt` prints the layout") {
    const auto dir = source_dir() / "tests" / "format";
    const Run check = run_ethos(dir, "fmt --check layout.policy");
    CHECK(check.exit_code == 1);
    CHECK(check.output == "layout.policy: not formatted (run `ethos fmt --write layout.policy`)\n");
    const Run golden = run_ethos(dir, "fmt --check layout.policy.fmt.golden");
    CHECK(golden.exit_code == 0);
    const Run print = run_ethos(dir, "fmt layout.policy");
    CHECK(print.exit_code == 0);
    CHECK(print.output == read_file(dir / "layout.policy.fmt.golden"));
}

TEST_CASE("format: catalogues keep their patterns as written, braces unescaped, and tables are laid out like a governor") {
    const Formatted f = format_text("c.scenario",
                                    "catalogue   c \"runs\"{ 1 \"w\" :\"2 W \\{W:1,A:0\\};3 A ...\" ;// one\n"
                                    "-2:\"\";}\ntable t{catalogue:c;scenarios:[s];characters:[a,b];}\n");
    REQUIRE(f.parsed);
    CHECK(f.text == "catalogue c \"runs\" {\n  1 \"w\": \"2 W {W:1,A:0};3 A ...\"; // one\n  -2: \"\";\n}\n"
                    "table t {\n  catalogue: c;\n  scenarios: [s];\n  characters: [a, b];\n}\n");
    CHECK(f.tree.find("(entry 1 \"w\" \"2 W {W:1,A:0};3 A ...\")") != std::string::npos);
    CHECK(f.tree.find("(entry -2 \"\")") != std::string::npos);
    const Formatted again = format_text("again.scenario", f.text);
    REQUIRE(again.parsed);
    CHECK(again.text == f.text);
    CHECK(again.tree == f.tree);
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("format: `--width` sets the columns a line may take, and a width ethos cannot lay out is refused") {
    const auto dir = source_dir() / "tests" / "format";
    const Run narrow = run_ethos(dir, "fmt --width 40 width.policy");
    CHECK(narrow.exit_code == 0);
    // At 40 columns the enum that fits in 100 breaks, one member a line with a trailing comma.
    CHECK(narrow.output.find("enum Wide {\n  first_member_name,\n  second_member_name,\n") != std::string::npos);
    CHECK(narrow.output.find("fn chain(x: number) -> string =\n  if x < 0 then \"negative\"\n  else if x == 0 then \"zero\"\n") !=
          std::string::npos);
    // What is laid out for 40 columns is the same program, and stays as it is at 40.
    const Formatted again = format_text("narrow.policy", narrow.output);
    REQUIRE(again.parsed);
    CHECK(again.tree == format_text("width.policy", read_file(dir / "width.policy")).tree);
    const Run wide = run_ethos(dir, "fmt --width 1000 width.policy");
    CHECK(wide.output.find("def logic: bool = some_condition_holds and another_condition_holds or") != std::string::npos);
    const Run bad = run_ethos(dir, "fmt --width 5 width.policy");
    CHECK(bad.exit_code == 2);
    CHECK(bad.output.find("--width") != std::string::npos);
}

TEST_CASE("format: a line is broken only where it does not fit, and never past what breaking can shorten") {
    const Formatted f = format_text("w.policy",
                                    "def d: number = f(\"a string that fits on the next line after the equals sign of the definition, and not before\");\n"
                                    "def e: number = f(\"a string longer than the line, which no break could shorten at all, so it stays just where it is\");\n"
                                    "def g: bool = name == \"a string longer than the line, which no break could shorten at all, so it stays just there\";\n"
                                    "def h: number = f(a, b);\n");
    REQUIRE(f.parsed);
    CHECK(f.text == "def d: number =\n  f(\"a string that fits on the next line after the equals sign of the definition, and not before\");\n"
                    "def e: number = f(\"a string longer than the line, which no break could shorten at all, so it stays just where it is\");\n"
                    "def g: bool = name == \"a string longer than the line, which no break could shorten at all, so it stays just there\";\n"
                    "def h: number = f(a, b);\n");
}

}  // namespace ethos::test

namespace ethos::test {

TEST_CASE("format: a call hugs its last argument, a call or a list, only when the arguments before it are short") {
    const Formatted hug = format_text("h.policy",
                                      "def h: number = send(to, note(code: 1, text: \"a text that is long enough to take the line past its width, even on the next line\"));\n"
                                      "def n: number = send(a_first_argument_that_is_long_enough, a_second_argument_that_is_long_enough, note(code: 1, text: t));\n");
    REQUIRE(hug.parsed);
    CHECK(hug.text == "def h: number = send(to, note(\n  code: 1,\n  text: \"a text that is long enough to take the line past its width, even on the next line\",\n));\n"
                      "def n: number = send(\n  a_first_argument_that_is_long_enough,\n  a_second_argument_that_is_long_enough,\n  note(code: 1, text: t),\n);\n");
}

}  // namespace ethos::test
