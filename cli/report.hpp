// Printing problems the way the user asked (text or JSON) on stderr.
#pragma once

#include <cstdio>
#include <fmt/format.h>

#include "api/pipeline.hpp"
#include "grammar/code_log.hpp"
#include "grammar/wording.hpp"
#include "cli/commands.hpp"
#include "ethos/json.hpp"
#include "ethos/result.hpp"

namespace ethos::cli {

// Prints every problem listed (and how many are not); returns how many errors and warnings there
// were, listed or not. Problems without a code (a case file that cannot be read, a compile error)
// are printed as text either way.
inline std::pair<std::size_t, std::size_t> report(const Common& common, const std::vector<Problem>& problems, std::size_t unlisted,
                                                  std::size_t unlisted_warnings = 0) {
    std::size_t errors = unlisted - unlisted_warnings, warnings = unlisted_warnings;
    std::vector<Problem> coded;
    for (const Problem& p : problems) {
        (p.severity == Severity::error ? errors : warnings)++;
        log_emitted_code(p.code);
        if (!p.code.empty()) coded.push_back(p);
    }
    if (common.error_format == "json" && !coded.empty()) {
        fmt::print(stderr, "{}", problems_json(coded));
    } else {
        for (const Problem& p : coded) fmt::print(stderr, "{}", p.text);
        if (unlisted > 0) fmt::print(stderr, "ethos: {} more diagnostics are not shown\n", unlisted);
    }
    for (const Problem& p : problems)
        if (p.code.empty()) fmt::print(stderr, "{}", p.text);
    return {errors, warnings};
}

template <typename T>
std::pair<std::size_t, std::size_t> report(const Common& common, const Loaded<T>& loaded) {
    return report(common, loaded.problems, loaded.unlisted);
}

inline std::pair<std::size_t, std::size_t> report(const Common& common, const Diagnostics& diags, const SourceSet& sources) {
    std::size_t unlisted = 0, unlisted_warnings = 0;
    const std::vector<Diagnostic> all = diags.sorted(sources);
    for (std::size_t i = Diagnostics::max_reported; i < all.size(); ++i) {
        ++unlisted;
        if (all[i].severity == Severity::warning) ++unlisted_warnings;
    }
    return report(common, pipeline::problems(diags, sources), unlisted, unlisted_warnings);
}

// The codes of the command line's own errors (docs/diagnostics.md, "The command line").
namespace code {
inline constexpr const char* usage = "E0900";        // the command line itself: a command, a flag, a value
inline constexpr const char* bad_value = "E0901";    // a flag's value that is malformed or out of range
inline constexpr const char* no_such = "E0902";      // a flag that names what the program does not have
inline constexpr const char* no_default = "E0903";   // no FILE, PATH or POLICY, and no project that gives one
inline constexpr const char* file = "E0904";         // a file or folder that cannot be written, or is not what is needed
inline constexpr const char* baseline = "E0905";     // a --baseline table that cannot be read
inline constexpr const char* request = "E0910";      // a decision request (a blackboard) that cannot be read or is invalid
inline constexpr const char* nothing = "E0912";      // a program with nothing of what the command needs
inline constexpr const char* run = "E0930";          // a run or a table that stopped
inline constexpr const char* tests = "E0931";        // ethos test or init: no test selected, or a new project's tests fail
inline constexpr const char* serve = "E0940";        // ethos serve cannot start (a socket, a policy)
inline constexpr const char* decision_log = "E0941"; // serve --decision-log cannot be opened, or its flags are misused
inline constexpr const char* decision_log_write = "E0942";   // serve's decision log cannot be written or rotated
inline constexpr const char* socket_mode = "E0943";  // serve --socket-mode: not an octal mode, or not applicable
inline constexpr const char* socket_group = "E0944"; // serve --socket-group: no such group, or not applicable
inline constexpr const char* shape = "E0913";        // a program that tune, sweep and lint cannot analyse exactly
}  // namespace code

// An error of the command line (a flag, a request, a file it names), printed as
// `WHERE: error[CODE]: MESSAGE` and its help, or with --error-format json as a problem whose
// `file` is WHERE. An empty WHERE is `ethos`.
inline void report_error(const Common& common, const char* error_code, const std::string& where, const std::string& message,
                         const std::string& help = {}) {
    const std::string at = where.empty() ? "ethos" : where;
    Problem p{Severity::error, error_code, Place{at}, message, help, {},
              fmt::format("{}: error[{}]: {}\n{}", at, error_code, message, help.empty() ? "" : "  help: " + help + "\n")};
    report(common, {p}, 0);
}

// The same at a place of the program (a run's fault, an expression the analysis cannot follow),
// shown with its line as a diagnostic is.
inline void report_error_at(const Common& common, const char* error_code, const SourceSet& sources, Range where, const std::string& message) {
    Diagnostics diags;
    diags.error(error_code, where, message);
    report(common, diags, sources);
}

using ethos::plural;   // grammar/wording.hpp

}  // namespace ethos::cli
