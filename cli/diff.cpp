#include "cli/diff.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <vector>

namespace ethos::cli {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t nl = text.find('\n', start);
        if (nl == std::string::npos) {
            out.push_back(text.substr(start) + "\n\\ No newline at end of file");
            break;
        }
        out.push_back(text.substr(start, nl - start));
        start = nl + 1;
    }
    return out;
}

struct Edit {
    char kind;          // ' ', '-', '+'
    std::size_t a, b;   // line indices in expected and actual (of the line, or where it would be)
};

// The edit script of a longest common subsequence. Goldens are small (hundreds of lines), so the
// quadratic table is fine; a common prefix and suffix are peeled off first.
std::vector<Edit> edits(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    std::size_t pre = 0;
    while (pre < a.size() && pre < b.size() && a[pre] == b[pre]) ++pre;
    std::size_t suf = 0;
    while (suf < a.size() - pre && suf < b.size() - pre && a[a.size() - 1 - suf] == b[b.size() - 1 - suf]) ++suf;
    const std::size_t n = a.size() - pre - suf, m = b.size() - pre - suf;
    std::vector<std::vector<std::uint32_t>> lcs(n + 1, std::vector<std::uint32_t>(m + 1, 0));
    for (std::size_t i = n; i-- > 0;)
        for (std::size_t j = m; j-- > 0;)
            lcs[i][j] = a[pre + i] == b[pre + j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
    std::vector<Edit> out;
    for (std::size_t k = 0; k < pre; ++k) out.push_back({' ', k, k});
    std::size_t i = 0, j = 0;
    while (i < n || j < m) {
        if (i < n && j < m && a[pre + i] == b[pre + j]) {
            out.push_back({' ', pre + i, pre + j});
            ++i, ++j;
        } else if (i < n && (j == m || lcs[i + 1][j] >= lcs[i][j + 1])) {
            out.push_back({'-', pre + i, pre + j});   // removals before additions, as diff -u
            ++i;
        } else {
            out.push_back({'+', pre + i, pre + j});
            ++j;
        }
    }
    for (std::size_t k = 0; k < suf; ++k) out.push_back({' ', pre + n + k, pre + m + k});
    return out;
}

std::string counted(std::size_t n, const char* one, const char* many) {
    return n == 1 ? fmt::format("1 {}", one) : fmt::format("{} {}", n, many);
}

}  // namespace

std::string table_changes_text(const scenario::TableChanges& c, const std::string& baseline) {
    std::vector<std::string> parts;
    auto add = [&](const std::vector<std::string>& names, const char* one, const char* many, const char* what) {
        if (!names.empty()) parts.push_back(fmt::format("{} {} ({})", counted(names.size(), one, many), what, fmt::join(names, ", ")));
    };
    add(c.added_characters, "column", "columns", "added");
    add(c.removed_characters, "column", "columns", "removed");
    add(c.added_scenarios, "row", "rows", "added");
    add(c.removed_scenarios, "row", "rows", "removed");
    std::string out;
    if (parts.empty() && c.cells.empty()) out = fmt::format("no cell changed against {}\n", baseline);
    else if (parts.empty()) out = fmt::format("{} changed against {}:\n", counted(c.cells.size(), "cell", "cells"), baseline);
    else
        out = fmt::format("against {}: {}; {}\n", baseline, fmt::join(parts, ", "),
                          c.cells.empty() ? std::string("no cell of both changed") : counted(c.cells.size(), "cell", "cells") + " of both changed:");
    auto shown = [](const std::optional<std::int64_t>& id) { return id ? std::to_string(*id) : std::string("?"); };
    for (const scenario::CellChange& cell : c.cells)
        out += fmt::format("  {} with {}: {} -> {}\n", cell.scenario, cell.character, shown(cell.before), shown(cell.now));
    if (c.policy) out += fmt::format("the baseline ran the policy {}, this table {}\n", c.policy->first, c.policy->second);
    return out;
}

std::string unified_diff(const std::string& expected, const std::string& actual, const std::string& expected_name,
                         const std::string& actual_name) {
    if (expected == actual) return {};
    const std::vector<std::string> a = lines_of(expected), b = lines_of(actual);
    const std::vector<Edit> script = edits(a, b);
    constexpr std::size_t context = 3;
    std::string out = fmt::format("--- {}\n+++ {}\n", expected_name, actual_name);
    std::size_t k = 0;
    while (k < script.size()) {
        if (script[k].kind == ' ') {
            ++k;
            continue;
        }
        // A hunk: from `context` lines before this change to `context` lines after the last change
        // that is no more than 2 * context lines of equal text away.
        std::size_t begin = k >= context ? k - context : 0;
        std::size_t end = k;
        while (end < script.size()) {
            if (script[end].kind != ' ') {
                ++end;
                continue;
            }
            std::size_t run = end;
            while (run < script.size() && script[run].kind == ' ') ++run;
            if (run == script.size() || run - end > 2 * context) {
                end = std::min(script.size(), end + context);
                break;
            }
            end = run;
        }
        std::size_t a_start = script[begin].a, b_start = script[begin].b, a_len = 0, b_len = 0;
        std::string body;
        for (std::size_t x = begin; x < end; ++x) {
            const Edit& e = script[x];
            if (e.kind != '+') ++a_len;
            if (e.kind != '-') ++b_len;
            body += e.kind;
            body += e.kind == '+' ? b[e.b] : a[e.a];
            body += '\n';
        }
        out += fmt::format("@@ -{},{} +{},{} @@\n", a_len ? a_start + 1 : a_start, a_len, b_len ? b_start + 1 : b_start, b_len);
        out += body;
        k = end;
    }
    return out;
}

}  // namespace ethos::cli
