#include "render/atlas_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cmath>
#include <set>

#include "render/atlas_csv.hpp"

namespace ethos::render {

namespace {

std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string trimmed(std::string s) {
    while (s.ends_with(' ')) s.pop_back();
    return s;
}

}  // namespace

std::string grid_values_text(const std::vector<double>& v, double step) {
    if (v.size() == 1) return fmt::format("fixed at {}", v[0]);
    const std::size_t n = v.size();
    // hi ends the grid even off the step; then say so.
    if (std::fabs(v.front() + static_cast<double>(n - 1) * step - v.back()) <= step * 1e-9)
        return fmt::format("{} to {} in steps of {}", v.front(), v.back(), step);
    if (n == 2) return fmt::format("{} and {}", v.front(), v.back());
    return fmt::format("{} to {} in steps of {}, and {}", v.front(), v[n - 2], step, v.back());
}

std::string sweep_summary(const SweepSummary& s) {
    const analysis::Grid& g = *s.grid;
    const std::size_t total = g.size();
    const std::string characters = s.span.size() == total
                                       ? fmt::format("{} character{}", total, total == 1 ? "" : "s")
                                       : fmt::format("characters {} to {} of {} (shard {}/{})", s.span.begin + 1,
                                                     s.span.end, total, s.shard, s.shards);
    std::string out =
        fmt::format("Swept {} in {} scenario{}, {}: {} scenario run{}.\n", characters, s.scenarios.size(),
                    s.scenarios.size() == 1 ? "" : "s", s.naive ? "naive" : "exact", s.runs, s.runs == 1 ? "" : "s");
    std::size_t name_w = 0;
    for (const std::string& t : s.traits) name_w = std::max(name_w, t.size());
    for (std::size_t t = 0; t < s.traits.size(); ++t) {
        const std::vector<double>& v = g.values[t];
        out += "  " + pad(s.traits[t], name_w) + "  ";
        out += grid_values_text(v, g.step) + (v.size() == 1 ? "\n" : fmt::format(" ({} values)\n", v.size()));
    }

    // The characters by behaviour: one column per behaviour seen, as in Table 1.
    std::set<analysis::Behaviour> seen;
    for (const auto& c : s.counts)
        for (const auto& [b, n] : c) seen.insert(b);
    std::vector<std::vector<std::string>> rows{{"scenario"}};
    for (const analysis::Behaviour& b : seen) rows[0].push_back(behaviour_text(b));
    for (std::size_t i = 0; i < s.scenarios.size(); ++i) {
        rows.push_back({s.scenarios[i]});
        for (const analysis::Behaviour& b : seen) {
            const auto it = s.counts[i].find(b);
            rows.back().push_back(std::to_string(it == s.counts[i].end() ? 0 : it->second));
        }
    }
    std::vector<std::size_t> widths(rows[0].size(), 0);
    for (const auto& row : rows)
        for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
    out += fmt::format("\nCharacters by behaviour (catalogue {}):\n", s.catalogue);
    for (const auto& row : rows) {
        std::string line;
        for (std::size_t c = 0; c < row.size(); ++c) line += (c ? "  " : "") + pad(row[c], widths[c]);
        out += trimmed(line) + "\n";
    }
    if (seen.count({analysis::Behaviour::Kind::unmatched, 0}))
        out += "  ?  the timeline matches no behaviour of the catalogue\n";
    if (seen.count({analysis::Behaviour::Kind::fault, 0})) out += "  !  the run stopped with a fault\n";
    if (!s.wrote.empty()) out += fmt::format("\nWrote {}.\n", fmt::join(s.wrote, " and "));
    return out;
}

std::string progress_line(std::size_t done, std::size_t total, double seconds) {
    constexpr std::size_t bar = 30;
    const double part = total ? static_cast<double>(std::min(done, total)) / static_cast<double>(total) : 1.0;
    const auto filled = static_cast<std::size_t>(part * bar);
    std::string line = fmt::format("sweep [{}{}] {:3}%  {} of {}", std::string(filled, '#'),
                                   std::string(bar - filled, '-'), static_cast<int>(part * 100), done, total);
    if (done > 0 && done < total) {
        const double left = seconds * static_cast<double>(total - done) / static_cast<double>(done);
        line += left < 120 ? fmt::format(", {:.0f} s left", left) : fmt::format(", {:.0f} min left", left / 60);
    }
    return line;
}

}  // namespace ethos::render
