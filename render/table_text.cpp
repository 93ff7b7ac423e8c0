#include "render/table_text.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace ethos::render {

namespace {

std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

}  // namespace

std::string table_text(const scenario::TableReport& r) {
    std::size_t name_w = 8, desc_w = 11;
    for (const scenario::TableReport::Row& row : r.rows) {
        name_w = std::max(name_w, row.scenario.size());
        desc_w = std::max(desc_w, row.description.size());
    }
    std::vector<std::size_t> widths;
    for (const std::string& c : r.characters) widths.push_back(std::max<std::size_t>(c.size(), 2));
    std::string out = r.title + "\n";
    if (!r.policy.empty()) out += fmt::format("policy {}\n", r.policy);
    out += "\n";
    std::string header = pad("scenario", name_w) + "  " + pad("description", desc_w);
    for (std::size_t i = 0; i < r.characters.size(); ++i) header += "  " + pad(r.characters[i], widths[i]);
    while (header.ends_with(' ')) header.pop_back();
    out += header + "\n";
    bool unmatched = false;
    for (const scenario::TableReport::Row& row : r.rows) {
        std::string line = pad(row.scenario, name_w) + "  " + pad(row.description, desc_w);
        for (std::size_t i = 0; i < row.cells.size(); ++i) {
            const scenario::TableReport::Cell& c = row.cells[i];
            std::string mark = c.id ? std::to_string(*c.id) : "?";
            if (!c.fault.empty()) mark = "!";
            unmatched |= !c.id || !c.fault.empty();
            line += "  " + pad(mark, widths[i]);
        }
        while (line.ends_with(' ')) line.pop_back();
        out += line + "\n";
    }
    out += fmt::format("\nBehaviours (catalogue {}):\n", r.catalogue);
    for (const auto& [id, doc] : r.legend) out += fmt::format("  {}  {}\n", id, doc);
    if (unmatched) {
        out += "  ?  the timeline matches no behaviour of the catalogue\n  !  the run stopped with a fault\n\nUnmatched runs:\n";
        for (const scenario::TableReport::Row& row : r.rows)
            for (std::size_t i = 0; i < row.cells.size(); ++i) {
                const scenario::TableReport::Cell& c = row.cells[i];
                if (c.id && c.fault.empty()) continue;
                out += fmt::format("  {} with {}: {}\n", row.scenario, r.characters[i],
                                   c.fault.empty() ? c.timeline : "stopped: " + c.fault);
            }
    }
    return out;
}

}  // namespace ethos::render
