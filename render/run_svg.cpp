#include "render/run_svg.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "render/run_text.hpp"
#include "render/svg.hpp"

namespace ethos::render {
namespace {

using I = std::int64_t;

using svg::char_w_16, svg::char_w_12, svg::char_w_11;
constexpr I chip_h = 16;        // a behaviour code's box
constexpr I row_h = 20;         // a box and the gap below it
constexpr I label_chars = 18;   // message labels are shortened to this many characters
constexpr I pad_x = 20;         // outer margin

constexpr const char* ink = "#222222";
constexpr const char* grey = "#666666";
constexpr const char* grid = "#e3e3e3";
constexpr const char* lane_line = "#cfcfcf";
constexpr const char* band = "#f6f6f6";
constexpr const char* message_colour = "#4c72b0";
constexpr const char* executed_colour = "#dd8452";
constexpr const char* recommended_colour = "#55a868";
constexpr const char* candidate_text = "#2f6b3f";
constexpr const char* fault_colour = "#c44e52";

using svg::width_of;

std::string esc(std::string_view s) { return svg::escape(s); }

enum class LaneKind { messages, executed, recommended };

struct Lane {
    LaneKind kind = LaneKind::messages;
    std::uint32_t agent = 0;
    std::string label, sublabel;
    I top = 0, height = 0;
};

using Key = std::pair<std::uint32_t, std::int64_t>;   // agent, step

struct Cells {
    std::map<Key, std::vector<std::string>> said;                            // message texts
    std::map<Key, std::vector<const scenario::DecisionRecord*>> decided;
};

std::string said_label(const std::vector<std::string>& texts) {
    std::vector<std::string> parts;
    for (const std::string& s : texts) parts.push_back(one_line(s));
    return shorten(fmt::format("{}", fmt::join(parts, " / ")), label_chars);
}

std::string behaviour_name(const governor::Program& p, std::uint32_t b) {
    return b < p.behaviours.size() ? p.behaviours[b] : fmt::format("#{}", b);
}

struct Svg {
    std::string out;

    void text(I x, I y, std::string_view s, I size, const char* fill, const char* anchor = "start", bool bold = false,
              const std::string& extra = {}) {
        out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{}{}{}>{}</text>\n", x, y, size, fill,
                           std::string_view(anchor) == "start" ? "" : fmt::format(" text-anchor=\"{}\"", anchor),
                           bold ? " font-weight=\"bold\"" : "", extra, esc(s));
    }
    void line(I x1, I y1, I x2, I y2, const char* stroke, const std::string& extra = {}) {
        out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\"{}/>\n", x1, y1, x2, y2, stroke, extra);
    }
    void rect(I x, I y, I w, I h, const char* fill, const std::string& extra = {}) {
        out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"{}/>\n", x, y, w, h, fill, extra);
    }
    // A behaviour code in a box; `faded` also strikes it through.
    void chip(I cx, I y, I w, std::string_view code, const char* fill, const char* stroke, const char* text_fill, bool faded,
              std::string_view tooltip) {
        out += faded ? "<g opacity=\"0.4\">" : "<g>";
        out += fmt::format("<title>{}</title>\n", esc(tooltip));
        rect(cx - w / 2, y, w, chip_h, fill, fmt::format(" rx=\"3\" stroke=\"{}\"", stroke));
        text(cx, y + 12, code, 11, text_fill, "middle", true);
        if (faded) line(cx - w / 2 + 2, y + chip_h / 2, cx + w / 2 - 2, y + chip_h / 2, ink, " stroke-width=\"1.5\"");
        out += "</g>\n";
    }
    void marker(I cx, I cy, std::string_view tooltip) {
        out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"{}\"><title>{}</title></circle>\n", cx, cy, message_colour,
                           esc(tooltip));
    }
};

// The x axis: steps 1 .. n, or as far as a step the trace shows.
I step_count(const scenario::Trace& t, const RunTimeline& tl) {
    I n = std::max<I>(t.steps_run, 0);
    for (std::int64_t s : tl.steps) n = std::max(n, s);
    if (t.fault) n = std::max(n, t.fault->step);
    return n;
}

// The figure's columns and lanes, before anything is placed vertically.
struct Layout {
    I n = 0;                  // steps
    I chip_w = 0, col = 0;    // a box, and a step's column, which holds one
    I left = 0, right = 24;   // the margins of the plot: lane labels, and messages' rotated labels
    std::vector<Lane> lanes;
};

// The lanes: message senders and deciding agents in activation order, then the governor's.
std::vector<Lane> lanes_of(const scenario::Trace& t, const RunTimeline& tl) {
    std::vector<Lane> lanes;
    for (const TimelineLane& l : tl.lanes)
        lanes.push_back({l.decides ? LaneKind::executed : LaneKind::messages, l.agent, l.label,
                         l.decides ? "executed" : "messages", 0, 0});
    const std::string governor = t.governor.empty() ? std::string("governor") : t.governor;
    for (const TimelineLane& l : tl.lanes)
        if (l.decides)
            lanes.push_back({LaneKind::recommended, l.agent, governor,
                             tl.deciders > 1 ? "recommended for " + l.label : std::string("recommended"), 0, 0});
    return lanes;
}

Layout layout_of(const scenario::Trace& t, const governor::Program& p, const Cells& cells) {
    const RunTimeline tl = run_timeline(t);
    Layout l;
    l.n = step_count(t, tl);
    // Boxes are as wide as the longest code shown; a step's column holds a box.
    std::size_t code_chars = 3;
    for (const scenario::DecisionRecord& d : t.decisions)
        for (const governor::CandidateReport& c : d.decision.candidates)
            code_chars = std::max(code_chars, text_width(behaviour_code(p, c.behaviour)));
    l.chip_w = static_cast<I>(code_chars) * char_w_11 + 12;
    l.col = std::max<I>({36, l.chip_w + 8, static_cast<I>(fmt::format("{}", l.n).size()) * char_w_11 + 10});
    l.lanes = lanes_of(t, tl);
    I longest_label = 0;
    for (Lane& lane : l.lanes) {
        longest_label = std::max({longest_label, width_of(lane.label, char_w_12), width_of(lane.sublabel, char_w_11)});
        I rows = 1;
        I chars = 0;
        if (lane.kind == LaneKind::messages) {
            for (const auto& [key, texts] : cells.said)
                if (key.first == lane.agent) chars = std::max(chars, static_cast<I>(text_width(said_label(texts))));
            lane.height = std::max<I>(48, 30 + chars * 5);
            l.right = std::max(l.right, chars * 5 + 12);
        } else {
            for (const auto& [key, ds] : cells.decided) {
                if (key.first != lane.agent) continue;
                I k = lane.kind == LaneKind::executed ? static_cast<I>(ds.size()) : 0;
                if (lane.kind == LaneKind::recommended)
                    for (const scenario::DecisionRecord* d : ds) k += static_cast<I>(d->decision.candidates.size());
                rows = std::max(rows, k);
            }
            lane.height = rows * row_h + 16;
        }
    }
    l.left = std::max<I>(100, longest_label + 2 * pad_x);
    return l;
}

// The header's lines: title, description, what was run, the fault.
struct Header {
    std::string title, description, info_line, fault_line;
};

Header header_of(const scenario::Trace& t) {
    Header h;
    h.title = fmt::format("{}: character {}", t.scenario.empty() ? std::string("run") : t.scenario, character_text(t));
    h.description = shorten(one_line(t.description), 120);
    std::vector<std::string> info;
    if (!t.world.empty()) info.push_back("world " + t.world);
    if (!t.policy.empty()) info.push_back("policy " + t.policy);
    if (!t.governor.empty()) info.push_back("governor " + t.governor);
    info.push_back(fmt::format("{} steps run, limit {}", t.steps_run, t.step_limit));
    if (t.ended) info.push_back(fmt::format("ended at step {}: {}", t.ended->step, one_line(t.ended->reason)));
    h.info_line = shorten(one_line(fmt::format("{}", fmt::join(info, ", "))), 140);
    h.fault_line =
        t.fault ? shorten(fmt::format("fault at step {}: {}", t.fault->step, one_line(t.fault->message)), 140) : std::string();
    return h;
}

// Draws the header; the y below it.
I draw_header(Svg& svg, const Header& h, bool fault) {
    I y = 26;
    svg.text(pad_x, y, h.title, 16, ink, "start", true);
    if (!h.description.empty()) svg.text(pad_x, y += 20, h.description, 12, "#444444");
    svg.text(pad_x, y += 18, h.info_line, 11, grey);
    if (fault) svg.text(pad_x, y += 16, h.fault_line, 11, fault_colour);
    return y;
}

// Where the lanes are drawn, once placed under the header.
struct Plot {
    I left = 0, col = 0, n = 0, top = 0, bottom = 0;

    I right() const { return left + n * col; }
    I centre(std::int64_t step) const { return left + (step - 1) * col + col / 2; }
};

// Bands, grid, lane labels, the step axis.
void draw_axes(Svg& svg, const Plot& plot, const std::vector<Lane>& lanes) {
    const I n = plot.n, col = plot.col, left = plot.left;
    for (std::size_t i = 0; i < lanes.size(); ++i) {
        const Lane& lane = lanes[i];
        if (i % 2 == 0) svg.rect(left, lane.top, std::max<I>(n * col, 1), lane.height, band);
        const I mid = lane.top + lane.height / 2;
        svg.text(left - 10, mid - 1, lane.label, 12, ink, "end", true);
        svg.text(left - 10, mid + 13, lane.sublabel, 11, grey, "end");
    }
    for (I s = 1; s <= n; ++s) svg.line(plot.centre(s), plot.top, plot.centre(s), plot.bottom, grid);
    for (const Lane& lane : lanes) svg.line(left, lane.top, plot.right(), lane.top, lane_line);
    svg.line(left, plot.bottom, plot.right(), plot.bottom, "#888888");
    for (I s = 1; s <= n; ++s) {
        svg.line(plot.centre(s), plot.bottom, plot.centre(s), plot.bottom + 4, "#888888");
        svg.text(plot.centre(s), plot.bottom + 17, std::to_string(s), 11, ink, "middle");
    }
    if (n == 0) svg.text(left, plot.bottom + 17, "no steps run", 11, grey);
    else svg.text(left + n * col / 2, plot.bottom + 34, "step", 12, grey, "middle");
}

// What the lane's agent said: a marker with its rotated label in a message lane, or a bare marker
// in a decision lane at a step where it said something without deciding.
void draw_said(Svg& svg, const Plot& plot, const Lane& lane, const Cells& cells) {
    for (const auto& [key, texts] : cells.said) {
        if (key.first != lane.agent || key.second < 1 || lane.kind == LaneKind::recommended) continue;
        const std::int64_t step = key.second;
        std::vector<std::string> parts;
        for (const std::string& s : texts) parts.push_back(one_line(s));
        const std::string tooltip = fmt::format("step {}: {}", step, fmt::join(parts, " / "));
        if (lane.kind == LaneKind::messages) {
            const I cx = plot.centre(step), cy = lane.top + lane.height - 12;
            svg.out += "<g>";
            svg.marker(cx, cy, tooltip);
            svg.text(cx + 4, cy - 7, said_label(texts), 11, ink, "start", false,
                     fmt::format(" transform=\"rotate(-45 {} {})\"", cx + 4, cy - 7));
            svg.out += "</g>\n";
        } else if (!cells.decided.count(key)) {
            svg.marker(plot.centre(step), lane.top + lane.height / 2, tooltip);
        }
    }
}

// The decisions in a decision lane: the behaviour executed, or the governor's candidates.
void draw_decided(Svg& svg, const Plot& plot, const Lane& lane, const Cells& cells, const governor::Program& p, I chip_w) {
    for (const auto& [key, ds] : cells.decided) {
        if (key.first != lane.agent || key.second < 1) continue;
        const std::int64_t step = key.second;
        const I cx = plot.centre(step);
        I row = 0;
        for (const scenario::DecisionRecord* d : ds) {
            const governor::Decision& dec = d->decision;
            if (lane.kind == LaneKind::executed) {
                const bool known = dec.executed < dec.candidates.size();
                const std::uint32_t b = known ? dec.candidates[dec.executed].behaviour : 0;
                svg.chip(cx, lane.top + 8 + row++ * row_h, chip_w, known ? behaviour_code(p, b) : "?", executed_colour,
                         executed_colour, "#ffffff", false,
                         fmt::format("step {}: {} executed ({})", step, known ? behaviour_name(p, b) : "?", dec.tie_break));
                continue;
            }
            for (std::uint32_t i = 0; i < dec.candidates.size(); ++i) {
                const governor::CandidateReport& c = dec.candidates[i];
                const bool recommended = std::find(dec.recommended.begin(), dec.recommended.end(), i) != dec.recommended.end();
                const std::string broken =
                    c.rules_broken.empty() ? std::string("none") : fmt::format("{}", fmt::join(c.rules_broken, ", "));
                svg.chip(cx, lane.top + 8 + row++ * row_h, chip_w, behaviour_code(p, c.behaviour),
                         recommended ? recommended_colour : "#ffffff", recommended_colour,
                         recommended ? "#ffffff" : candidate_text, c.desirability <= 0,
                         fmt::format("step {}: {}, desirability {}, {}; rules broken: {}. {}", step, behaviour_name(p, c.behaviour),
                                     governor::desirability_text(c.desirability, p), recommended ? "recommended" : "not recommended", broken, c.explanation));
            }
        }
    }
}

void draw_fault(Svg& svg, const Plot& plot, std::int64_t step, const std::string& fault_line) {
    const I cx = plot.centre(step);
    svg.out += fmt::format("<g><title>{}</title>\n", esc(fault_line));
    svg.line(cx, plot.top - 4, cx, plot.bottom, fault_colour, " stroke-width=\"2\" stroke-dasharray=\"4 3\"");
    svg.text(cx, plot.top - 8, "fault", 11, fault_colour, "middle", true);
    svg.out += "</g>\n";
}

enum class Symbol { marker, executed, recommended, candidate, faded, fault, none };
using LegendItems = std::vector<std::pair<Symbol, std::string>>;

// The codes of the behaviours that were candidates, with their names.
LegendItems code_key(const scenario::Trace& t, const governor::Program& p) {
    std::vector<bool> used(p.behaviours.size(), false);
    for (const scenario::DecisionRecord& d : t.decisions)
        for (const governor::CandidateReport& c : d.decision.candidates)
            if (c.behaviour < used.size()) used[c.behaviour] = true;
    LegendItems key;
    for (std::uint32_t b = 0; b < used.size(); ++b)
        if (used[b]) key.push_back({Symbol::none, fmt::format("{} = {}", behaviour_code(p, b), behaviour_name(p, b))});
    return key;
}

// Legend items left to right from row_y, wrapped to the figure's width.
void place_legend(Svg& svg, const LegendItems& items, I width, I& row_y) {
    I x = pad_x;
    for (const auto& item : items) {
        const I symbol_w = item.first == Symbol::none ? 0 : 30;
        const I w = symbol_w + width_of(item.second, char_w_11) + 22;
        if (x > pad_x && x + w > width - pad_x) {
            x = pad_x;
            row_y += 20;
        }
        switch (item.first) {
            case Symbol::marker: svg.marker(x + 11, row_y - 4, item.second); break;
            case Symbol::executed:
                svg.chip(x + 12, row_y - 12, 24, "", executed_colour, executed_colour, "#ffffff", false, item.second);
                break;
            case Symbol::recommended:
                svg.chip(x + 12, row_y - 12, 24, "", recommended_colour, recommended_colour, "#ffffff", false, item.second);
                break;
            case Symbol::candidate:
                svg.chip(x + 12, row_y - 12, 24, "", "#ffffff", recommended_colour, candidate_text, false, item.second);
                break;
            case Symbol::faded:
                svg.chip(x + 12, row_y - 12, 24, "", "#ffffff", recommended_colour, candidate_text, true, item.second);
                break;
            case Symbol::fault:
                svg.line(x + 12, row_y - 13, x + 12, row_y + 3, fault_colour, " stroke-width=\"2\" stroke-dasharray=\"4 3\"");
                break;
            case Symbol::none: break;
        }
        svg.text(x + symbol_w, row_y, item.second, 11, ink);
        x += w;
    }
}

// The legend, then the codes' meanings, from `y`; the y below them.
I draw_legend(Svg& svg, const scenario::Trace& t, const governor::Program& p, I width, I y) {
    LegendItems legend{{Symbol::marker, "message sent"},
                       {Symbol::executed, "behaviour executed"},
                       {Symbol::recommended, "recommended by the governor"},
                       {Symbol::candidate, "candidate not recommended"},
                       {Symbol::faded, "desirability 0"}};
    if (t.fault) legend.push_back({Symbol::fault, "fault"});
    const LegendItems key = code_key(t, p);
    place_legend(svg, legend, width, y);
    if (!key.empty()) {
        y += 22;
        place_legend(svg, key, width, y);
    }
    return y;
}

}  // namespace

std::string run_svg(const scenario::Trace& t, const governor::Program& p) {
    Cells cells;
    for (const scenario::Message& m : t.messages)
        if (m.from < t.agents.size() && !t.agents[m.from].sink) cells.said[{m.from, m.step}].push_back(m.text);
    for (const scenario::DecisionRecord& d : t.decisions) cells.decided[{d.agent, d.step}].push_back(&d);
    Layout layout = layout_of(t, p, cells);
    const Header header = header_of(t);
    const I width = std::max<I>({480, layout.left + layout.n * layout.col + layout.right,
                                 width_of(header.title, char_w_16) + 2 * pad_x, width_of(header.description, char_w_12) + 2 * pad_x,
                                 width_of(header.info_line, char_w_11) + 2 * pad_x, width_of(header.fault_line, char_w_11) + 2 * pad_x});

    Svg svg;
    Plot plot{layout.left, layout.col, layout.n, draw_header(svg, header, t.fault.has_value()) + 26, 0};
    I lane_top = plot.top;
    for (Lane& lane : layout.lanes) {
        lane.top = lane_top;
        lane_top += lane.height;
    }
    plot.bottom = lane_top;
    draw_axes(svg, plot, layout.lanes);
    for (const Lane& lane : layout.lanes) {
        draw_said(svg, plot, lane, cells);
        if (lane.kind != LaneKind::messages) draw_decided(svg, plot, lane, cells, p, layout.chip_w);
    }
    if (t.fault && t.fault->step >= 1) draw_fault(svg, plot, t.fault->step, header.fault_line);
    const I height = draw_legend(svg, t, p, width, plot.bottom + 62) + 18;
    return svg::document(width, height, header.title, svg.out);
}

}  // namespace ethos::render
