#include "render/atlas_csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ethos::render {

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string behaviour_text(const analysis::Behaviour& b) {
    switch (b.kind) {
        case analysis::Behaviour::Kind::id:
            return std::to_string(b.id);
        case analysis::Behaviour::Kind::unmatched:
            return "?";
        case analysis::Behaviour::Kind::fault:
            return "!";
    }
    return "?";
}

std::string atlas_csv_header(const std::vector<std::string>& traits, const std::vector<std::string>& scenarios) {
    std::vector<std::string> names;
    for (const std::string& t : traits) names.push_back(csv_field(t));
    for (const std::string& s : scenarios) names.push_back(csv_field(s));
    return fmt::format("{}\n", fmt::join(names, ","));
}

std::string atlas_csv_rows(const analysis::Grid& grid, analysis::Span span, std::size_t scenarios,
                           const std::vector<analysis::Behaviour>& marks) {
    // Every number is formatted once per call, not once per row.
    std::vector<std::vector<std::string>> numbers;
    for (const std::vector<double>& values : grid.values) {
        numbers.emplace_back();
        for (double v : values) numbers.back().push_back(fmt::format("{}", v));
    }
    std::string out;
    out.reserve(span.size() * (grid.values.size() * 5 + scenarios * 2));
    std::vector<std::size_t> c = grid.coords(span.begin);
    for (std::size_t i = 0; i < span.size(); ++i) {
        for (std::size_t t = 0; t < c.size(); ++t) {
            if (t) out += ',';
            out += numbers[t][c[t]];
        }
        for (std::size_t s = 0; s < scenarios; ++s) {
            out += ',';
            out += behaviour_text(marks[s * span.size() + i]);
        }
        out += '\n';
        for (std::size_t t = c.size(); t-- > 0;) {
            if (++c[t] < grid.values[t].size()) break;
            c[t] = 0;
        }
    }
    return out;
}

}  // namespace ethos::render
