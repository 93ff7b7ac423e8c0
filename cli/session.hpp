// What `run`, `table` and `test` share: a scenario file loaded through the API with its policy
// (or the one given by --policy) and its knowledge base (or the one given by --kb), and one
// thread's governor workspace over it. Problems are reported on stderr; the exit code says which kind.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "api/access.hpp"
#include "cli/commands.hpp"
#include "ethos/scenarios.hpp"

namespace ethos::cli {

struct SessionOptions {
    std::string file;
    std::string policy;     // replaces every scenario's policy
    std::string kb;         // replaces the policy's case file
    bool skip_if_idle = false;   // a file with no scenario or table: a session without a governor
};

struct Session {
    explicit Session(Scenarios s);

    Scenarios scenarios;
    const scenario::RunProgram& run;
    // This thread's runner, and its governor workspace and interpreter; null only with
    // `skip_if_idle` for a file that declares nothing to run.
    std::optional<Runner> runner;
    governor::Workspace* governor = nullptr;
    scenario::Interpreter* interpreter = nullptr;

    const SourceSet& sources() const;    // every file of the program, for positions
};

// Null when loading failed; `exit` then says why (bad_input).
std::unique_ptr<Session> open_session(const Common& common, const SessionOptions& options, int& exit);

// Writes an output file; on failure says so on stderr, naming the flag.
bool write_file(const Common& common, const std::string& path, const std::string& text, const char* flag);

// The scenarios declared in the file itself (not in its imports), in order.
std::vector<std::uint32_t> root_scenarios(const Session& s);

}  // namespace ethos::cli
