// The grammar itself: PEGTL's analysis, limits, encodings and positions.
#include <doctest/doctest.h>

#include "golden.hpp"
#include "grammar/parser.hpp"

namespace ethos::test {
namespace {

struct Parsed {
    bool ok = false;
    std::string diagnostics;
};

Parsed parse_text(const std::string& text) {
    SourceSet sources;
    Diagnostics diags;
    const auto file = sources.add("t.policy", text);
    auto module = parse_module(sources, file, diags);
    Parsed p{module.has_value(), {}};
    for (const auto& d : diags.sorted(sources)) p.diagnostics += render_text(d, sources);
    return p;
}

}  // namespace

TEST_CASE("grammar: PEGTL's analyze() finds no problem (no infinite loops, no left recursion)") {
    CHECK(analyze_grammar() == 0);
}

TEST_CASE("grammar: a megabyte of `(` is a positioned error, not a stack overflow") {
    const Parsed p = parse_text("def x = " + std::string(1 << 20, '('));
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:1:"));
    CHECK(p.diagnostics.find("error[E0101]: nesting is deeper than 96 levels") != std::string::npos);
    // The snippet of a one-megabyte line is clipped to a readable window.
    CHECK(p.diagnostics.size() < 600);
}

TEST_CASE("grammar: nesting is bounded for every recursive construct") {
    CHECK_FALSE(parse_text("def x = " + std::string(200000, '-') + "1;").ok);
    std::string nots;
    for (int i = 0; i < 100000; ++i) nots += "not ";
    CHECK_FALSE(parse_text("def x = " + nots + "true;").ok);
    std::string lists;
    for (int i = 0; i < 100000; ++i) lists += "list<";
    CHECK_FALSE(parse_text("input x: " + lists + "int;").ok);
    // 90 levels are fine.
    CHECK(parse_text("def x = " + std::string(90, '(') + "1" + std::string(90, ')') + ";").ok);
}

TEST_CASE("grammar: an empty file and a file of comments are valid modules") {
    CHECK(parse_text("").ok);
    CHECK(parse_text("// nothing here\n\n// at all").ok);
}

TEST_CASE("grammar: invalid UTF-8 and NUL bytes are rejected with their position") {
    Parsed p = parse_text("def a = 1;\ndef b = \"\xC3\x28\";\n");
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:2:10: error[E0002]: invalid UTF-8 byte 0xC3"));
    p = parse_text(std::string("def a = 1;\0", 11));
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:1:11: error[E0002]: file contains a NUL byte"));
}

TEST_CASE("grammar: columns count characters, not bytes, after non-ASCII text") {
    const Parsed p = parse_text("def a = \"é→\" +;\n");
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:1:15: error[E0100]: expected an operand"));
}

TEST_CASE("grammar: columns in a long line count every character, across the blocks they are indexed by") {
    // Columns are counted from an index every 64 bytes: characters of two and three bytes that
    // straddle block boundaries, on a line far longer than a block, on the second line of a file
    // that starts with a byte-order mark.
    std::string line = "const s: string = \"";
    for (int i = 0; i < 5000; ++i) line += (i % 3 == 0 ? "é" : i % 3 == 1 ? "→" : "a");
    line += "\" +;\n";
    const Parsed p = parse_text("\xEF\xBB\xBF" "const a: int = 1;\n" + line);
    CHECK_FALSE(p.ok);
    // 18 characters before the string, 5002 in it with its quotes, then ` +;`: the `;` is column 5023.
    CHECK(p.diagnostics.starts_with("t.policy:2:5023: error[E0100]: expected an operand"));
    SourceSet sources;
    const auto file = sources.add("u.policy", "\xEF\xBB\xBF" "ab\n" + std::string(200, 'x') + "é" + std::string(100, 'y'));
    const SourceFile& f = sources.file(file);
    CHECK(f.line_col(3).column == 1);                       // just after the mark
    CHECK(f.line_col(5).column == 3);
    CHECK(f.line_col(6 + 200).column == 201);               // the é
    CHECK(f.line_col(6 + 202).column == 202);               // after it, one character on
    CHECK(f.line_col(6 + 302).column == 302);               // the end of the file
    CHECK(f.line_col(6 + 302).line == 2);
}

TEST_CASE("grammar: CRLF line endings keep line and column numbers right") {
    const Parsed p = parse_text("def a = 1;\r\ndef b = ;\r\n");
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:2:9: error[E0100]: expected an expression"));
}

TEST_CASE("grammar: a byte-order mark is skipped") {
    CHECK(parse_text("\xEF\xBB\xBF" "def a = 1;\n").ok);
}

TEST_CASE("grammar: integer and number literals out of range are errors") {
    CHECK(parse_text("def a = 99999999999999999999;").diagnostics.find("error[E0102]") != std::string::npos);
    CHECK(parse_text("def a = 1e999;").diagnostics.find("error[E0102]: number literal `1e999` is out of range") !=
          std::string::npos);
}

TEST_CASE("grammar: names longer than 128 characters are rejected") {
    CHECK(parse_text("def " + std::string(128, 'a') + " = 1;").ok);
    const Parsed p = parse_text("def " + std::string(129, 'a') + " = 1;");
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.starts_with("t.policy:1:5: error[E0104]: this name is 129 characters long; the limit is 128"));
}

TEST_CASE("grammar: catalogues and tables, with their own messages at each must point") {
    CHECK(parse_text("catalogue c \"doc\" { 1 \"one\": \"2 W {W:1,A:0} ...\"; -2: \"\"; }\n"
                     "table t \"doc\" { catalogue: c; scenarios: [s]; characters: [a]; }\n").ok);
    CHECK(parse_text("catalogue c {}\ntable t {}\n").ok);
    // Braces are text in a pattern, and an escape still works.
    CHECK(parse_text("catalogue c { 1: \"2 W \\{W:1,A:0\\}\"; }").ok);
    // The words stay usable as names.
    CHECK(parse_text("def table = 1;\ndef catalogue = table;\n").ok);
    Parsed p = parse_text("catalogue c { 1: 2; }");
    CHECK(p.diagnostics.starts_with("t.policy:1:18: error[E0100]: expected the entry's pattern, a string such as \"2 REM; 3 SNZ\""));
    p = parse_text("catalogue c { 1 \"2 W\"; }");
    CHECK(p.diagnostics.starts_with("t.policy:1:22: error[E0100]: expected `:` and the entry's pattern"));
    p = parse_text("catalogue c { 1: \"2 W\" }");
    CHECK(p.diagnostics.starts_with("t.policy:1:24: error[E0100]: expected `;`"));
    p = parse_text("catalogue c { one: \"2 W\"; }");
    CHECK(p.diagnostics.starts_with("t.policy:1:15: error[E0100]: expected `}` to close the body, or another item"));
    p = parse_text("catalogue c { 1: \"2 W\\q\"; }");
    CHECK(p.diagnostics.find("error[E0100]: unknown escape sequence") != std::string::npos);
    p = parse_text("catalogue c { 1: \"2 W; }\n");
    CHECK(p.diagnostics.find("error[E0100]: this string is not closed before the end of the line") != std::string::npos);
    p = parse_text("catalogue c { 1 \"{x}\": \"2 W\"; }");
    CHECK(p.diagnostics.find("error[E0103]: interpolation is not allowed here") != std::string::npos);
    p = parse_text("catalogue c { 99999999999999999999: \"2 W\"; }");
    CHECK(p.diagnostics.find("error[E0102]: entry id `99999999999999999999` does not fit in 64 bits") != std::string::npos);
    p = parse_text("table t { catalogue c; }");
    CHECK(p.diagnostics.starts_with("t.policy:1:11: error[E0100]: expected `}` to close the body, or another item"));
    p = parse_text("table { }");
    CHECK(p.diagnostics.starts_with("t.policy:1:7: error[E0100]: expected a name"));
}

}  // namespace ethos::test
