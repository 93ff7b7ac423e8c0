#include "render/atlas_svg.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <tuple>

#include "render/atlas_csv.hpp"
#include "render/run_text.hpp"
#include "render/svg.hpp"

namespace ethos::render {

namespace {

using I = std::int64_t;

constexpr I pad_x = 20;
using svg::char_w_16, svg::char_w_12, svg::char_w_11;
constexpr std::size_t legend_chars = 100;                  // a legend text wraps here

constexpr const char* ink = "#222222";
constexpr const char* grey = "#666666";
constexpr const char* frame_colour = "#888888";
// One colour per catalogue entry, by its place in the catalogue; then no entry and a fault.
constexpr const char* palette[] = {"#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860",
                                   "#da8bc3", "#ccb974", "#64b5cd", "#2f4b7c", "#a05195", "#7f7f00"};
constexpr const char* unmatched_colour = "#d9d9d9";
constexpr const char* fault_colour = "#111111";

using svg::width_of;

std::string esc(std::string_view s) { return svg::escape(s); }

std::string text(I x, I y, std::string_view s, I size, const char* fill, std::string_view extra = {}) {
    return fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{}>{}</text>\n", x, y, size, fill, extra,
                       esc(s));
}

// The words of `s` in lines of at most `max` code points (a longer word gets a line of its own).
std::vector<std::string> wrap(const std::string& s, std::size_t max) {
    std::vector<std::string> lines;
    std::string line;
    std::size_t from = 0;
    const std::string flat = one_line(s);
    while (from <= flat.size()) {
        std::size_t to = flat.find(' ', from);
        if (to == std::string::npos) to = flat.size();
        const std::string word = flat.substr(from, to - from);
        if (!word.empty()) {
            if (!line.empty() && text_width(line) + 1 + text_width(word) > max) {
                lines.push_back(line);
                line.clear();
            }
            line += line.empty() ? word : " " + word;
        }
        from = to + 1;
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
}

struct Key {
    std::string colour;
    std::string label;  // `2`, `?`, `!`
    std::string doc;
};

Key key_of(const analysis::Behaviour& b, const catalogue::CatalogueInfo* entries) {
    using K = analysis::Behaviour::Kind;
    if (b.kind == K::unmatched) return {unmatched_colour, "?", "the timeline matches no behaviour of the catalogue"};
    if (b.kind == K::fault) return {fault_colour, "!", "the run stopped with a fault"};
    if (entries)
        for (std::size_t i = 0; i < entries->entries.size(); ++i)
            if (entries->entries[i].id == b.id)
                return {palette[i % std::size(palette)], behaviour_text(b), entries->entries[i].doc};
    return {unmatched_colour, behaviour_text(b), ""};
}

// Every `every`-th index of an axis of `n` cells: at most eleven ticks.
std::size_t tick_every(std::size_t n) { return std::max<std::size_t>(1, (n + 10) / 11); }

// A trait's value at an index of the grid, as the figure writes it.
std::string value_at(const analysis::Grid& grid, std::uint32_t trait, std::size_t index) {
    return grid_text(grid.values[trait][index], grid.step);
}

// The header's lines. The title names the axes and where every other trait is held.
struct Header {
    std::string title, description, info;
};

Header header_of(const HeatMap& m) {
    const analysis::Grid& grid = *m.grid;
    const analysis::Frame& f = m.frame;
    std::vector<std::string> axes, held;
    if (f.x) axes.push_back(m.traits[*f.x]);
    if (f.y) axes.push_back(m.traits[*f.y]);
    for (std::uint32_t t = 0; t < grid.values.size(); ++t)
        if (t != f.x && t != f.y) held.push_back(fmt::format("{} = {}", m.traits[t], value_at(grid, t, f.held[t])));
    Header h;
    h.title = m.scenario + ": behaviours";
    if (!axes.empty()) h.title += fmt::format(" by {}", fmt::join(axes, " and "));
    if (!held.empty()) h.title += fmt::format(" at {}", fmt::join(held, ", "));
    h.description = shorten(one_line(m.description), 120);
    h.info = fmt::format("catalogue {}; grid step {}; {} x {} characters", m.catalogue, fmt::format("{}", grid.step), f.width,
                         f.height);
    return h;
}

// Where the cells are drawn.
struct Plot {
    I left = 0, top = 0, cell = 0, w = 0, h = 0;

    I bottom() const { return top + h; }
};

// The cells: a run of equal neighbours in a row is one rectangle, and so are equal runs in the
// rows above it; grouped by behaviour.
std::map<analysis::Behaviour, std::string> cell_rects(const HeatMap& m, const Plot& plot) {
    const analysis::Frame& f = m.frame;
    struct Block {
        std::size_t x0, x1, y0, y1;  // cells [x0, x1) of rows [y0, y1]
        analysis::Behaviour b;
    };
    std::vector<Block> blocks, open;
    for (std::size_t row = 0; row < f.height; ++row) {
        std::vector<Block> next;
        for (std::size_t x = 0; x < f.width;) {
            const analysis::Behaviour& b = m.cells[row * f.width + x];
            std::size_t end = x + 1;
            while (end < f.width && m.cells[row * f.width + end] == b) ++end;
            auto below = std::find_if(open.begin(), open.end(),
                                      [&](const Block& k) { return k.x0 == x && k.x1 == end && k.b == b; });
            if (below != open.end()) {
                next.push_back(*below);
                next.back().y1 = row;
                open.erase(below);
            } else {
                next.push_back({x, end, row, row, b});
            }
            x = end;
        }
        blocks.insert(blocks.end(), open.begin(), open.end());
        open = std::move(next);
    }
    blocks.insert(blocks.end(), open.begin(), open.end());
    std::sort(blocks.begin(), blocks.end(),
              [](const Block& a, const Block& b) { return std::tie(a.b, a.y0, a.x0) < std::tie(b.b, b.y0, b.x0); });
    std::map<analysis::Behaviour, std::string> rects;
    const I cell = plot.cell;
    for (const Block& k : blocks)
        rects[k.b] += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>\n",
                                  plot.left + static_cast<I>(k.x0) * cell, plot.top + static_cast<I>(f.height - 1 - k.y1) * cell,
                                  static_cast<I>(k.x1 - k.x0) * cell, static_cast<I>(k.y1 - k.y0 + 1) * cell);
    return rects;
}

// Axes: ticks at cell centres, every few values; the traits' names.
std::string axes_svg(const HeatMap& m, const Plot& plot) {
    const analysis::Frame& f = m.frame;
    const I left = plot.left, top = plot.top, cell = plot.cell, bottom = plot.bottom();
    std::string body;
    if (f.x) {
        for (std::size_t k = 0; k < f.width; k += tick_every(f.width)) {
            const I cx = left + static_cast<I>(k) * cell + cell / 2;
            body += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{3}\"/>\n", cx, bottom,
                                bottom + 4, frame_colour);
            body += text(cx, bottom + 17, value_at(*m.grid, *f.x, k), 11, ink, " text-anchor=\"middle\"");
        }
        body += text(left + plot.w / 2, bottom + 34, m.traits[*f.x], 12, grey, " text-anchor=\"middle\"");
    }
    if (f.y) {
        for (std::size_t k = 0; k < f.height; k += tick_every(f.height)) {
            const I cy = top + static_cast<I>(f.height - 1 - k) * cell + cell / 2;
            body += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\"/>\n", left - 4, cy,
                                left, frame_colour);
            body += text(left - 7, cy + 4, value_at(*m.grid, *f.y, k), 11, ink, " text-anchor=\"end\"");
        }
        const I ax = pad_x + 12, ay = top + plot.h / 2;
        body += text(ax, ay, m.traits[*f.y], 12, grey,
                     fmt::format(" text-anchor=\"middle\" transform=\"rotate(-90 {} {})\"", ax, ay));
    }
    return body;
}

// The legend from `y`: each behaviour shown, with its entry's text. Widens `width` to its lines;
// the y of its last line.
I draw_legend(std::string& body, const HeatMap& m, const std::map<analysis::Behaviour, std::string>& rects, I y, I& width) {
    const std::string heading = fmt::format("Behaviours (catalogue {}):", m.catalogue);
    body += text(pad_x, y, heading, 12, ink, " font-weight=\"bold\"");
    for (const auto& [b, rs] : rects) {
        (void)rs;
        const Key k = key_of(b, m.entries);
        y += 20;
        body += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"14\" fill=\"{}\" stroke=\"{}\"/>\n", pad_x,
                            y - 11, k.colour, frame_colour);
        body += text(pad_x + 22, y, k.label, 11, ink, " font-weight=\"bold\"");
        bool first = true;
        for (const std::string& line : wrap(k.doc, legend_chars)) {
            if (!first) y += 15;
            first = false;
            body += text(pad_x + 44, y, line, 11, ink);
            width = std::max(width, pad_x + 44 + width_of(line, char_w_11) + pad_x);
        }
    }
    return y;
}

}  // namespace

std::string grid_text(double x, double step) {
    const double hair = step * 1e-6;
    for (int digits = 0; digits <= 17; ++digits) {
        std::string s = fmt::format("{:.{}f}", x, digits);
        double back = 0;
        std::from_chars(s.data(), s.data() + s.size(), back);
        if (std::fabs(back - x) <= hair) return s == "-0" ? "0" : s;
    }
    return fmt::format("{}", x);
}

std::string heat_map_file(const std::string& scenario, const std::vector<std::string>& traits,
                          const analysis::Grid& grid, const analysis::Slice& slice) {
    if (!slice.trait) return scenario + ".svg";
    return fmt::format("{}-{}-{}.svg", scenario, traits[*slice.trait],
                       grid_text(grid.values[*slice.trait][slice.index], grid.step));
}

std::string atlas_svg(const HeatMap& m) {
    const analysis::Frame& f = m.frame;
    const Header h = header_of(m);

    // Ticks and the plot's place.
    Plot plot;
    plot.cell = std::clamp<I>(480 / static_cast<I>(std::max(f.width, f.height)), 3, 48);
    plot.w = static_cast<I>(f.width) * plot.cell;
    plot.h = static_cast<I>(f.height) * plot.cell;
    I y_label_w = 0;
    if (f.y)
        for (std::size_t k = 0; k < f.height; k += tick_every(f.height))
            y_label_w = std::max(y_label_w, width_of(value_at(*m.grid, *f.y, k), char_w_11));
    plot.left = pad_x + (f.y ? 18 + y_label_w + 10 : 0);
    I y = 26;
    std::string body = text(pad_x, y, h.title, 16, ink, " font-weight=\"bold\"");
    if (!h.description.empty()) body += text(pad_x, y += 20, h.description, 12, "#444444");
    body += text(pad_x, y += 18, h.info, 11, grey);
    plot.top = y + 20;

    const std::map<analysis::Behaviour, std::string> rects = cell_rects(m, plot);
    for (const auto& [b, rs] : rects) {
        const Key k = key_of(b, m.entries);
        body += fmt::format("<g fill=\"{}\"><title>{}</title>\n{}</g>\n", k.colour,
                            esc(k.doc.empty() ? k.label : k.label + ": " + k.doc), rs);
    }
    body += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{}\"/>\n", plot.left, plot.top,
                        plot.w, plot.h, frame_colour);
    body += axes_svg(m, plot);

    I width = std::max<I>({480, plot.left + plot.w + pad_x, width_of(h.title, char_w_16) + 2 * pad_x,
                           width_of(h.description, char_w_12) + 2 * pad_x, width_of(h.info, char_w_11) + 2 * pad_x});
    const I height = draw_legend(body, m, rects, plot.bottom() + (f.x ? 62 : 30), width) + 20;
    return svg::document(width, height, h.title, body);
}

}  // namespace ethos::render
