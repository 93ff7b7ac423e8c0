// Fuzz target: the formatter round trip. For any input that parses, its canonical layout
// format(parse(x)) parses again, formatting that is byte-identical (the layout is stable), the
// two trees are equal without positions (formatting keeps the meaning), and the same comments
// are there (each may move, none is lost, changed or duplicated). Each broken property is a
// finding, reported by abort().
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common.hpp"
#include "grammar/formatter.hpp"
#include "grammar/parser.hpp"

namespace {

struct Formatted {
    bool parsed = false;
    std::string text;
    std::string tree;
    std::vector<std::string> comments;   // sorted, without trailing blanks
    std::string problems;
};

Formatted format(const std::string& name, std::string text) {
    using namespace ethos;
    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t file = sources.add(name, std::move(text));
    auto module = parse_module(sources, file, diags);
    Formatted f;
    if (!module) {
        for (const Diagnostic& d : diags.sorted(sources)) f.problems += render_text(d, sources);
        return f;
    }
    f.parsed = true;
    f.text = format_module(*module, sources);
    f.tree = dump_ast(*module, sources, false);
    for (const ast::Comment& c : module->comments) {
        std::string text(sources.slice(c.range));
        while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.pop_back();
        f.comments.push_back(std::move(text));
    }
    std::sort(f.comments.begin(), f.comments.end());
    return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using ethos::fuzz::finding;
    const Formatted once = format("fuzz.policy", std::string(reinterpret_cast<const char*>(data), size));
    if (!once.parsed) return 0;
    const Formatted twice = format("formatted.policy", once.text);
    if (!twice.parsed) finding("the formatted text does not parse", "--- formatted:\n" + once.text + "\n--- its errors:\n" + twice.problems);
    if (twice.text != once.text) finding("formatting is not stable", "--- once:\n" + once.text + "\n--- twice:\n" + twice.text);
    if (twice.tree != once.tree) finding("formatting changed the meaning", "--- before:\n" + once.tree + "\n--- after:\n" + twice.tree);
    if (twice.comments != once.comments) finding("formatting lost, changed or duplicated a comment", "--- formatted:\n" + once.text);
    return 0;
}
