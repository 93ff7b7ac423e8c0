// The codes of `ethos lint`'s findings and what each is about: the one table that the checker
// reads to check `allow` declarations, the analysis to match them, and the command line to check
// `--allow` and `--deny`. A new finding adds its row here (and to docs/diagnostics.md). Below the
// checker, which resolves the `allow`s, so that the governor's program holds them without it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "grammar/source.hpp"

namespace ethos::shape {

// What a finding is placed on, which is what an `allow` of it names.
enum class LintSubject { rule, behaviour, knowledge, character, allow };

struct LintCode {
    std::string_view code;
    LintSubject subject;
};

inline constexpr LintCode lint_codes[] = {
    {"L001", LintSubject::rule},        // a rule that never fires
    {"L002", LintSubject::behaviour},   // a behaviour never recommended
    {"L003", LintSubject::knowledge},   // a coverage hole of the case base
    {"L004", LintSubject::knowledge},   // contradictory cases of the case base
    {"L005", LintSubject::character},   // a character on a breakpoint
    {"L006", LintSubject::allow},       // an allow without a reason
    {"L007", LintSubject::allow},       // an allow that matches no finding
    {"L008", LintSubject::knowledge},   // a case value no query of the scenarios has
};

inline std::optional<LintSubject> lint_subject(std::string_view code) {
    for (const LintCode& c : lint_codes)
        if (c.code == code) return c.subject;
    return std::nullopt;
}

// The word an `allow` uses for a subject.
inline std::string_view subject_word(LintSubject s) {
    switch (s) {
        case LintSubject::rule: return "rule";
        case LintSubject::behaviour: return "behaviour";
        case LintSubject::knowledge: return "knowledge";
        case LintSubject::character: return "character";
        case LintSubject::allow: return "allow";
    }
    return "?";
}

// An `allow` of lint findings: every finding of `code` on the subject is accepted.
struct AllowInfo {
    std::string code;
    LintSubject subject = LintSubject::rule;
    std::string name;                         // the declaration's name; a rule: its id
    std::optional<std::string> reason;        // none: not written
    Range range;                              // the declaration
};

}  // namespace ethos::shape
