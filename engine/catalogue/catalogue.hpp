// Timelines and catalogues of named behaviours. A run's timeline is its decisions in step order,
// written `2 REM; 3 SNZ; 10 FUP {FUP:0,REC:0,CALL:0}`: the step, the short code of the executed
// behaviour and, when the decision had several candidates, every candidate in order with its
// desirability. A catalogue entry's pattern is a timeline that may end in ` ...` (the run may go
// on). Parsing, rendering and matching live here, pure and domain-free, so that the checker, the
// interpreter, the analyses and the renderers share one definition of the format (docs/language.md
// §5). A module of its own, under all of them: it sees nothing of the engine.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "grammar/source.hpp"

namespace ethos::catalogue {

// One decision of a finished run.
struct TimelineEntry {
    std::int64_t step = 0;
    std::string code;                                      // the executed behaviour's short code
    std::vector<std::pair<std::string, int>> candidates;   // in order, with D; empty: a single candidate

    friend bool operator==(const TimelineEntry&, const TimelineEntry&) = default;
};

struct TimelinePattern {
    struct Entry {
        std::int64_t step = 0;
        std::string code;
        // With braces: the candidates in order with their desirability. Without: a decision that
        // had a single candidate.
        std::optional<std::vector<std::pair<std::string, int>>> candidates;

        friend bool operator==(const Entry&, const Entry&) = default;
    };
    std::vector<Entry> entries;
    bool open_ended = false;   // ends in `...`: more decisions may follow the last entry

    friend bool operator==(const TimelinePattern&, const TimelinePattern&) = default;
};

struct CatalogueEntry {
    std::int64_t id = 0;
    std::string doc;
    TimelinePattern pattern;
    Range range;               // the entry in its catalogue
};

struct CatalogueInfo {
    std::uint32_t symbol = 0;  // the catalogue's symbol in CheckedProgram::symbols
    std::vector<CatalogueEntry> entries;   // in source order
};

// ---------------------------------------------------------------- parsing

// Byte offsets into the text of a pattern, [begin, end).
struct PatternSpan {
    std::uint32_t begin = 0, end = 0;
};

// Where each part of a parsed pattern was written, aligned with TimelinePattern::entries.
struct PatternSpans {
    struct Entry {
        PatternSpan whole, step, code, braces;             // braces: empty when there are none
        std::vector<std::pair<PatternSpan, PatternSpan>> candidates;   // code, desirability
    };
    std::vector<Entry> entries;
};

struct ParsedPattern {
    TimelinePattern pattern;
    PatternSpans spans;
};

struct PatternError {
    PatternSpan at;
    std::string message;
    std::string help;
};

// The syntax of a pattern only: `<step> <CODE> [{CODE:D,…}]` entries separated by `;`, optionally
// ending in `...` (after a space or a `;`). Spaces and tabs are free between tokens; a step and its
// code need one between them. Whether the codes exist, the steps increase, a brace list holds the
// entry's own code and every D is 0 or 1 is the checker's business (a D too large for an int is
// kept as INT_MAX). The empty pattern is the run without decisions; `...` alone is any run.
std::variant<ParsedPattern, PatternError> parse_pattern(std::string_view text);

// A run's timeline as `timeline_text` writes it (no `...`); nothing when it is not one.
std::optional<std::vector<TimelineEntry>> parse_timeline(std::string_view text);

// ---------------------------------------------------------------- rendering

// `2 REM; 3 SNZ; 10 FUP {FUP:0,REC:0,CALL:0}`; the empty timeline is "".
std::string timeline_text(const std::vector<TimelineEntry>& timeline);
// The same for a pattern, ending in ` ...` (or `...` alone) when it is open-ended.
std::string pattern_text(const TimelinePattern& pattern);

// ---------------------------------------------------------------- matching

// Entries correspond one to one, in order: the same step and the same executed code. A pattern
// entry with braces needs the same candidates, in the same order, with the same desirabilities; one
// without braces needs a decision that had a single candidate. Without `...` the timeline ends
// with the pattern's last entry; with it, further decisions may follow. In other words: the
// timeline's text equals the pattern's, or (open-ended) begins with it.
bool matches(const TimelinePattern& pattern, const std::vector<TimelineEntry>& timeline);

// Where a timeline leaves a pattern: the index of the first entry that differs (the pattern's
// length when the timeline ends early or goes on past a closed pattern); nothing when it matches.
std::optional<std::size_t> first_mismatch(const TimelinePattern& pattern, const std::vector<TimelineEntry>& timeline);

// The id of the first entry, in source order, whose pattern the timeline matches.
std::optional<std::int64_t> match_catalogue(const CatalogueInfo& catalogue, const std::vector<TimelineEntry>& timeline);

}  // namespace ethos::catalogue
