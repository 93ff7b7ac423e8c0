// What the fuzz targets share: where the project's files are, a private scratch folder for the
// targets whose engine entry point reads a file, and the facility policy compiled once.
//
// A target reports a finding by crashing: a sanitizer report, an uncaught exception, or abort()
// after printing what property failed. Everything else (any diagnostic, any Error) is a pass.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "engine/checker/program.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::fuzz {

namespace fs = std::filesystem;

inline fs::path source_dir() { return ETHOS_SOURCE_DIR; }
inline fs::path stdlib_dir() { return ETHOS_STDLIB_DIR; }

// A folder of this process's own, removed at exit: /tmp/ethos-fuzz-<target>-<pid>.
inline const fs::path& scratch_dir(const char* target) {
    static const fs::path dir = [&] {
        fs::path d = fs::temp_directory_path() / ("ethos-fuzz-" + std::string(target) + "-" + std::to_string(::getpid()));
        fs::remove_all(d);
        fs::create_directories(d);
        return d;
    }();
    // Registered after `dir` is constructed, so it runs before `dir` is destroyed.
    static const bool removed_at_exit = std::atexit([] {
        std::error_code ec;
        fs::remove_all(scratch_dir(""), ec);
    }) == 0;
    (void)removed_at_exit;
    return dir;
}

// Writes `bytes` to `path` exactly; aborts if the scratch folder is unusable (not a finding of
// the engine, but a fuzz run that tests nothing must not look clean).
inline void write_bytes(const fs::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
}

// Reports a broken property and stops the run, so that libFuzzer saves the input.
[[noreturn]] inline void finding(const char* what, std::string_view detail = {}) {
    std::fprintf(stderr, "\nfuzz finding: %s\n%.*s\n", what, static_cast<int>(detail.size()), detail.data());
    std::abort();
}

// A policy or scenario loaded, checked and compiled, with the sources its ranges point into.
struct Compiled {
    SourceSet sources;
    std::optional<check::CheckedProgram> checked;
};

// Loads and checks `file`; aborts on any error, since the shipped files must pass.
inline std::unique_ptr<Compiled> load_checked(const fs::path& file) {
    auto c = std::make_unique<Compiled>();
    Diagnostics diags;
    check::Program program = check::load_program(c->sources, file.string(), {stdlib_dir()}, diags);
    if (!program.modules.empty() && !diags.has_errors())
        c->checked = check::check_program(std::move(program), c->sources, {.warn_unused = false}, diags);
    if (diags.has_errors()) {
        std::string text;
        for (const Diagnostic& d : diags.sorted(c->sources)) text += render_text(d, c->sources);
        finding("a shipped file does not check", text);
    }
    return c;
}

}  // namespace ethos::fuzz
