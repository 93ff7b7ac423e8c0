// Printing problems the way the user asked (text or JSON) on stderr.
#pragma once

#include <cstdio>
#include <fmt/format.h>

#include "api/pipeline.hpp"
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

inline std::string plural(std::size_t n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

}  // namespace ethos::cli
