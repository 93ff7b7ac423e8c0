// The code the documentation shows is the code that is built and tested, and the user-facing docs
// and shipped comments cite what a user has (the paper, the project's docs), not the developers'
// notes on the reference implementation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "golden.hpp"

namespace ethos::test {

TEST_CASE("docs: docs/api.md shows examples/embed/embed.cpp exactly as it is built and run") {
    const std::string page = read_file(source_dir() / "docs" / "api.md");
    const std::string code = read_file(source_dir() / "examples" / "embed" / "embed.cpp");
    REQUIRE(!code.empty());
    CHECK_MESSAGE(page.find("```cpp\n" + code + "```\n") != std::string::npos,
                  "docs/api.md's first example differs from examples/embed/embed.cpp");
}

TEST_CASE("docs: docs/serve.md shows examples/serve/client.py exactly as it is run") {
    const std::string page = read_file(source_dir() / "docs" / "serve.md");
    const std::string code = read_file(source_dir() / "examples" / "serve" / "client.py");
    REQUIRE(!code.empty());
    CHECK_MESSAGE(page.find("```python\n" + code + "```\n") != std::string::npos, "docs/serve.md's client differs from examples/serve/client.py");
}

namespace {

// A paragraph of user-facing text: a file, the line it starts on, and its text.
struct Paragraph {
    std::string file;
    std::size_t line = 0;
    std::string text;
};

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t begin = 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos) end = text.size();
        lines.push_back(text.substr(begin, end - begin));
        begin = end + 1;
    }
    return lines;
}

bool blank(std::string_view s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
}

// Markdown: a paragraph is a maximal run of non-blank lines.
std::vector<Paragraph> markdown_paragraphs(const std::string& file, const std::string& text) {
    std::vector<Paragraph> out;
    const std::vector<std::string> lines = lines_of(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (blank(lines[i])) continue;
        Paragraph p{file, i + 1, {}};
        for (; i < lines.size() && !blank(lines[i]); ++i) p.text += lines[i] + "\n";
        out.push_back(std::move(p));
    }
    return out;
}

// The `//` comment of a line of a policy or scenario, if any: the text after the first `//` that is
// not inside a string literal. `whole` tells whether only blanks precede it.
bool comment_of(const std::string& line, std::string& comment, bool& whole) {
    bool in_string = false;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const char c = line[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '/' && line[i + 1] == '/') {
            comment = line.substr(i + 2);
            whole = blank(std::string_view(line).substr(0, i));
            return true;
        }
    }
    return false;
}

// A policy or scenario: a paragraph is a maximal run of lines that hold nothing but a comment, or
// the comment after the code of one line.
std::vector<Paragraph> comment_paragraphs(const std::string& file, const std::string& text) {
    std::vector<Paragraph> out;
    const std::vector<std::string> lines = lines_of(text);
    bool open = false;   // the last paragraph is a run of whole-line comments that may go on
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::string comment;
        bool whole = false;
        if (!comment_of(lines[i], comment, whole)) {
            open = false;
            continue;
        }
        if (whole && open) {
            out.back().text += comment + "\n";
            continue;
        }
        out.push_back(Paragraph{file, i + 1, comment + "\n"});
        open = whole;
    }
    return out;
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// The positions of the quirk labels `Q<digits>` of a text that stand as words.
std::vector<std::size_t> quirk_labels(const std::string& text) {
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i + 1 < text.size(); ++i) {
        if (text[i] != 'Q' || (i > 0 && word_char(text[i - 1]))) continue;
        std::size_t j = i + 1;
        while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])) != 0) ++j;
        if (j == i + 1 || (j < text.size() && word_char(text[j]))) continue;
        at.push_back(i);
    }
    return at;
}

bool has_word(const std::string& text, std::string_view word) {
    for (std::size_t i = text.find(word); i != std::string::npos; i = text.find(word, i + 1)) {
        const bool before = i > 0 && word_char(text[i - 1]);
        const bool after = i + word.size() < text.size() && word_char(text[i + word.size()]);
        if (!before && !after) return true;
    }
    return false;
}

}  // namespace

// The rule. The user-facing docs (README.md, the user's pages of docs/, the facility template's
// README and the case base's notes) and the comments of every shipped policy and scenario
// (policies/, scenarios/, stdlib/, templates/facility/) are read as paragraphs: a Markdown
// paragraph is a run of non-blank lines; in a .policy or .scenario file it is a run of lines that
// are only a `//` comment, or the comment that ends one line of code. In them:
//   - the word `SPEC` does not occur (the developers' notes on the reference are not shipped);
//   - `shared/` does not occur (nor, so, `../shared`: a user has no such folder);
//   - every quirk label `Q<n>` (a word) is followed, later in its paragraph, by
//     `reference-fidelity.md`, the page that explains the quirks; that page itself is exempt from
//     this one clause.
TEST_CASE("docs: user docs and shipped comments cite the paper and the project's docs, not SPEC or ../shared") {
    const std::filesystem::path root = source_dir();
    std::vector<Paragraph> paragraphs;
    std::size_t files = 0;
    for (const char* doc : {"README.md", "docs/language.md", "docs/tuning.md", "docs/facility.md", "docs/projects.md",
                            "docs/api.md", "docs/serve.md", "docs/reference-fidelity.md", "policies/cases/medication.md",
                            "templates/facility/README.md"}) {
        const std::string text = read_file(root / doc);
        REQUIRE_MESSAGE(!text.empty(), doc);
        for (Paragraph& p : markdown_paragraphs(doc, text)) paragraphs.push_back(std::move(p));
        ++files;
    }
    for (const char* dir : {"policies", "scenarios", "stdlib", "templates/facility"}) {
        std::vector<std::filesystem::path> found;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(root / dir)) {
            const std::string ext = entry.path().extension().string();
            if (entry.is_regular_file() && (ext == ".policy" || ext == ".scenario")) found.push_back(entry.path());
        }
        std::sort(found.begin(), found.end());
        for (const std::filesystem::path& f : found) {
            const std::string name = f.lexically_relative(root).generic_string();
            for (Paragraph& p : comment_paragraphs(name, read_file(f))) paragraphs.push_back(std::move(p));
            ++files;
        }
    }
    CHECK(files >= 25);   // the test reads the files it means to

    for (const Paragraph& p : paragraphs) {
        INFO(p.file, ":", p.line, ":\n", p.text);
        CHECK_MESSAGE(!has_word(p.text, "SPEC"), "cites SPEC");
        CHECK_MESSAGE(p.text.find("shared/") == std::string::npos, "names the developers' shared/ folder");
        if (p.file == "docs/reference-fidelity.md") continue;
        const std::vector<std::size_t> labels = quirk_labels(p.text);
        if (!labels.empty())
            CHECK_MESSAGE(p.text.find("reference-fidelity.md", labels.back()) != std::string::npos,
                          "a quirk label without a pointer to docs/reference-fidelity.md after it");
    }
}

TEST_CASE("docs: the paragraph rule of the test above, on examples") {
    const auto md = [](const std::string& text) { return markdown_paragraphs("x.md", text); };
    CHECK(md("a\nb\n\nc\n").size() == 2);
    CHECK(quirk_labels("Q8, Q20 and (Q1)").size() == 3);
    CHECK(quirk_labels("FAQ1 Q8x Q E0300 Qn").empty());
    CHECK(has_word("see SPEC §4", "SPEC"));
    CHECK_FALSE(has_word("SPECIAL specs", "SPEC"));
    const std::vector<Paragraph> c = comment_paragraphs("x.policy",
        "// one\n// two\ndef a = \"// not a comment\";\ndef b = 1;   // trailing\n// three\n\n// four\n");
    REQUIRE(c.size() == 4);
    CHECK(c[0].text == " one\n two\n");
    CHECK(c[1].text == " trailing\n");
    CHECK(c[1].line == 4);
    CHECK(c[2].text == " three\n");
    CHECK(c[3].text == " four\n");
}

}  // namespace ethos::test
