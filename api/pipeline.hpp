// The one pipeline, written once: source files → AST → checked program → evaluation graph →
// governor. The public facade (Policy, Scenarios) is built on it, and so are ethos's own
// language tools (`check`, `dump`), which need a stage's output rather than a governor. Nothing
// else assembles the stages.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/checker/program.hpp"
#include "engine/governor/governor.hpp"
#include "engine/scenario/program.hpp"
#include "ethos/result.hpp"
#include "grammar/diagnostic.hpp"

namespace ethos::pipeline {

struct Files {
    std::vector<std::string> roots;                              // each checked with what it imports
    std::optional<std::filesystem::path> stdlib;                 // none: the built-in standard library
    std::optional<std::filesystem::path> policy_override;        // replaces every scenario's policy
    std::vector<std::filesystem::path> import_path;              // searched for imports not beside their file
    std::vector<std::pair<std::string, std::string>> memory;     // files given as text, by name
    bool warn_unused = true;
    bool roots_regular_only = false;                             // a root may not be a stream (check::LoadOptions)
    bool parse_only = false;                                     // stop after parsing and linking (`dump --stage ast`)
};

// The files parsed and checked. The sources live on the heap: positions and governors point
// into them, wherever the Checked moves.
struct Checked {
    std::unique_ptr<SourceSet> sources = std::make_unique<SourceSet>();
    Diagnostics diags;
    std::vector<check::CheckedProgram> programs;   // one per root that could be loaded
    std::vector<check::Program> parsed;            // instead, with Files::parse_only

    bool ok() const { return !diags.has_errors() && (!programs.empty() || !parsed.empty()); }
};

// One root, with the built-in standard library.
inline Files root(std::string file, bool parse_only = false) {
    Files f;
    f.roots = {std::move(file)};
    f.parse_only = parse_only;
    return f;
}

// Loads and checks every root (in one SourceSet: a file shared by two roots is reported once).
Checked check(const Files& files);

// The diagnostics as values, sorted, deduplicated, at most Diagnostics::max_reported of them
// (`unlisted` counts the others).
std::vector<Problem> problems(const Diagnostics& diags, const SourceSet& sources, std::size_t* unlisted = nullptr);

// A compile error, as a problem of `file`: "file: error: message".
Problem compile_problem(const std::string& file, const std::string& message);
// A problem whose message is its whole text (a case file's, which names its own place).
Problem plain_problem(const std::string& text);
// A case file that cannot be read or does not fit its policy (E0920), placed from the knowledge
// module's `SOURCE:LINE:COL: message`. A problem of the file as a whole (it is missing, too large,
// not a regular file) is placed at `named_at`, the policy's `source:` that names the file, when
// given: `facility.policy:47:11: error[E0920]: cases/mini.csv: cannot read the case base: …`.
Problem case_base_problem(const std::string& source, const std::string& text, const SourceSet* sources = nullptr,
                          std::optional<Range> named_at = std::nullopt);
// The same for a governor whose case base could not be read: placed at its policy's `source:`
// unless another file replaced it (--kb, LoadOptions::case_base).
Problem knowledge_problem(const governor::Governor& governor, const SourceSet& sources);

// `dump --stage graph`: the program's governor compiled, one line per node.
Result<std::string> graph_text(const check::CheckedProgram& program, const SourceSet& sources);

// What compiling each governor of the checked programs finds that checking cannot: a constant
// whose folding faults, and what is wrong with the case base it names (a cell that cannot be
// read, a categorical value no query can give). `ethos check` reports them with the diagnostics;
// a case base named by several programs is loaded and reported once.
struct CaseBaseChecked {
    std::string path;
    std::size_t cases = 0;
};
struct CompileCheck {
    std::vector<Problem> problems;
    std::vector<CaseBaseChecked> case_bases;   // those that loaded, in the order first named
};
CompileCheck compile_check(const Checked& checked);

struct GovernorOptions {
    std::optional<std::string> name;             // the governor, when there are several
    std::optional<std::string> case_base;        // replaces the policy's case file
    kb::Method method = kb::Method::kd_tree;
};

// A checked program's governor, compiled, with its case base loaded and indexed.
std::unique_ptr<governor::Governor> build_governor(governor::Program program, const SourceSet& sources,
                                                           const GovernorOptions& options);

}  // namespace ethos::pipeline
