// Diagnostics are values: a stable code, a severity, where, what, and an optional help line.
// Every stage collects them in a Diagnostics list instead of stopping at the first problem.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ethos/result.hpp"
#include "grammar/source.hpp"

namespace ethos {

struct Note {
    Range range;
    std::string message;
};

struct Diagnostic {
    std::string code;               // "E0101"; stable, documented in docs/diagnostics.md
    Severity severity = Severity::error;
    std::optional<Range> range;     // absent when no source text is involved (a missing file)
    std::string path;               // used when range is absent
    std::string message;
    std::string help;               // empty when there is nothing to add
    std::vector<Note> notes;
};

class Diagnostics {
public:
    static constexpr std::size_t max_reported = 200;  // more are counted, not printed

    Diagnostic& error(std::string code, Range range, std::string message, std::string help = {});
    Diagnostic& warning(std::string code, Range range, std::string message, std::string help = {});
    Diagnostic& file_error(std::string code, std::string path, std::string message, std::string help = {});

    bool has_errors() const { return errors_ > 0; }
    std::size_t error_count() const { return errors_; }
    std::size_t size() const { return items_.size(); }
    const std::vector<Diagnostic>& items() const { return items_; }

    // Sorted by file and position, duplicates (same code, place and message) removed. A file loaded
    // twice (checked as a root and imported by another root) reports its problems once.
    std::vector<Diagnostic> sorted(const SourceSet& sources) const;

private:
    Diagnostic& add(Diagnostic d);
    std::vector<Diagnostic> items_;
    std::size_t errors_ = 0;
};

// `file:line:col: error[E0101]: message`, the source line with a caret, then help and notes.
std::string render_text(const Diagnostic& d, const SourceSet& sources);
// One JSON array of objects with the same content.
std::string render_json(const std::vector<Diagnostic>& ds, const SourceSet& sources);

// A diagnostic as the public API's value: its places in lines and columns, its text rendered.
Problem to_problem(const Diagnostic& d, const SourceSet& sources);
// Problems as one JSON array, as `--error-format json` prints them.
std::string render_json(const std::vector<Problem>& problems);

}  // namespace ethos
