// Fuzz target: parse + check. The input is a policy or scenario file in a folder laid out like
// the project's, so that its imports (and a scenario's `policy "…"`) can name the shipped files:
// `import "medication/domain.policy";`, `import "characters.policy";`, `import std.psrb;`,
// `import "../policies/facility.policy";` all resolve. Whatever the input, loading and checking
// end in a program or in diagnostics, and the diagnostics render.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/pipeline.hpp"
#include "common.hpp"

namespace {

namespace fs = std::filesystem;

// <scratch>/policies/: links to every entry of policies/, scenarios/ and the `_` fixtures of
// tests/diagnostics; the fuzzed file is <scratch>/policies/fuzz.policy.
fs::path make_workspace() {
    const fs::path dir = ethos::fuzz::scratch_dir("check") / "policies";
    fs::create_directories(dir);
    const fs::path src = ethos::fuzz::source_dir();
    for (const char* from : {"policies", "scenarios", "tests/diagnostics"})
        for (const auto& entry : fs::directory_iterator(src / from)) {
            const std::string name = entry.path().filename().string();
            if (std::string(from) == "tests/diagnostics" && !name.starts_with("_")) continue;
            if (!fs::exists(dir / name)) fs::create_symlink(entry.path(), dir / name);
        }
    return dir / "fuzz.policy";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ethos;
    static const fs::path path = make_workspace();
    fuzz::write_bytes(path, std::string_view(reinterpret_cast<const char*>(data), size));
    // The check stage alone, with the built-in standard library: pipeline::check loads (parses and
    // links) the file with what it imports and checks each program it could load.
    pipeline::Files files;
    files.roots = {path.string()};
    const pipeline::Checked checked = pipeline::check(files);
    const SourceSet& sources = *checked.sources;
    const Diagnostics& diags = checked.diags;
    if (!checked.programs.empty()) {
        for (const check::CheckedProgram& program : checked.programs) (void)check::dump_checked(program, sources);
    } else if (!diags.has_errors()) {
        fuzz::finding("the loader returned no module without a diagnostic");
    }
    const std::vector<Diagnostic> sorted = diags.sorted(sources);
    for (const Diagnostic& d : sorted) (void)render_text(d, sources);
    (void)render_json(sorted, sources);
    return 0;
}
