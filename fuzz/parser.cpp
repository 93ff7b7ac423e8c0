// Fuzz target: the parser. Any bytes are either a module or positioned diagnostics; rendering
// those (the source line and the caret) must work on any text, too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ethos;
    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t file = sources.add("fuzz.policy", std::string(reinterpret_cast<const char*>(data), size));
    auto module = parse_module(sources, file, diags);
    if (!module && !diags.has_errors()) {
        std::fprintf(stderr, "fuzz finding: the parser failed without a diagnostic\n");
        std::abort();
    }
    const std::vector<Diagnostic> sorted = diags.sorted(sources);
    for (const Diagnostic& d : sorted) (void)render_text(d, sources);
    (void)render_json(sorted, sources);
    return 0;
}
