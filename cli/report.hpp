// Printing diagnostics the way the user asked (text or JSON) on stderr.
#pragma once

#include <cstdio>
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "ethos/json.hpp"
#include "ethos/result.hpp"
#include "grammar/diagnostic.hpp"

namespace ethos::cli {

// Prints every diagnostic; returns how many were errors and warnings.
inline std::pair<std::size_t, std::size_t> report(const Common& common, const Diagnostics& diags, const SourceSet& sources) {
    auto all = diags.sorted(sources);
    std::size_t errors = 0, warnings = 0;
    for (const Diagnostic& d : all) (d.severity == Severity::error ? errors : warnings)++;
    const std::size_t hidden = all.size() > Diagnostics::max_reported ? all.size() - Diagnostics::max_reported : 0;
    all.resize(all.size() - hidden);
    if (common.error_format == "json") {
        fmt::print(stderr, "{}", render_json(all, sources));
    } else {
        for (const Diagnostic& d : all) fmt::print(stderr, "{}", render_text(d, sources));
        if (hidden > 0) fmt::print(stderr, "ethos: {} more diagnostics are not shown\n", hidden);
    }
    return {errors, warnings};
}

// The same for what loading through the API found. Problems without a code (a case file that
// cannot be read, a compile error) are printed as text either way.
template <typename T>
std::pair<std::size_t, std::size_t> report(const Common& common, const Loaded<T>& loaded) {
    std::size_t errors = 0, warnings = 0;
    std::vector<Problem> coded;
    for (const Problem& p : loaded.problems) {
        (p.severity == Severity::error ? errors : warnings)++;
        if (!p.code.empty()) coded.push_back(p);
    }
    if (common.error_format == "json" && !coded.empty()) {
        fmt::print(stderr, "{}", problems_json(coded));
    } else {
        for (const Problem& p : loaded.problems)
            if (!p.code.empty()) fmt::print(stderr, "{}", p.text);
        if (loaded.unlisted > 0) fmt::print(stderr, "ethos: {} more diagnostics are not shown\n", loaded.unlisted);
    }
    for (const Problem& p : loaded.problems)
        if (p.code.empty()) fmt::print(stderr, "{}", p.text);
    return {errors + loaded.unlisted, warnings};
}

inline std::string plural(std::size_t n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

}  // namespace ethos::cli
