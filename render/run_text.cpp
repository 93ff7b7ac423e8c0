#include "render/run_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "engine/graph/format.hpp"
#include "render/decision.hpp"
#include "render/number.hpp"

namespace ethos::render {
namespace {

// The length of the valid UTF-8 sequence starting at s[i], or 0 when it is not one.
std::size_t sequence_length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;   // the range of the second byte
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;         // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else {
        return 0;
    }
    if (i + n > s.size()) return 0;
    if (b(i + 1) < lo || b(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
    return n;
}

// Valid UTF-8 without control characters (newlines kept when asked).
std::string clean(std::string_view s, bool keep_newlines) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
        const std::size_t n = sequence_length(s, i);
        if (n == 0) {
            out += '?';
            ++i;
            continue;
        }
        if (n == 1) {
            const char c = s[i];
            if (c == '\n' && keep_newlines) out += c;
            else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) out += ' ';
            else out += c;
        } else {
            out.append(s.substr(i, n));
        }
        i += n;
    }
    return out;
}

std::string pad(const std::string& s, std::size_t width, bool right_align = false) {
    const std::size_t w = text_width(s);
    if (w >= width) return s;
    const std::string fill(width - w, ' ');
    return right_align ? fill + s : s + fill;
}

void rstrip(std::string& line) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
}

// A table: columns padded to their widest cell, two spaces apart, no trailing spaces.
std::string table(const std::vector<std::string>& headers, const std::vector<bool>& right,
                  const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width(headers.size());
    for (std::size_t c = 0; c < headers.size(); ++c) {
        width[c] = text_width(headers[c]);
        for (const auto& r : rows) width[c] = std::max(width[c], text_width(r[c]));
    }
    const auto line = [&](const std::vector<std::string>& cells) {
        std::string out;
        for (std::size_t c = 0; c < cells.size(); ++c) out += (c ? "  " : "") + pad(cells[c], width[c], right[c]);
        rstrip(out);
        return out + "\n";
    };
    std::string out = line(headers);
    std::vector<std::string> rule;
    for (std::size_t w : width) rule.emplace_back(w, '-');
    out += line(rule);
    for (const auto& r : rows) out += line(r);
    return out;
}

std::string number_list(const std::vector<std::int64_t>& xs) {
    return xs.empty() ? std::string("none") : fmt::format("{}", fmt::join(xs, ", "));
}

// `text` with every line after the first indented by `indent` spaces, no line ending in spaces.
std::string indented(const std::string& text, std::size_t indent) {
    std::string out, line;
    for (char c : text + "\n") {
        if (c != '\n') {
            line += c;
            continue;
        }
        rstrip(line);
        // Appended piece by piece: `"\n" + temporary` makes g++ 12 at -O3 report a false -Wrestrict.
        if (!out.empty()) {
            out += '\n';
            if (!line.empty()) out.append(indent, ' ');
        }
        out += line;
        line.clear();
    }
    return out;
}

const governor::CandidateReport* executed_of(const governor::Decision& d) {
    return d.executed < d.candidates.size() ? &d.candidates[d.executed] : nullptr;
}

}  // namespace

// ------------------------------------------------------------------ shared helpers

std::string one_line(std::string_view s) { return clean(s, false); }

std::size_t text_width(std::string_view s) {
    std::size_t n = 0;
    for (char c : s)
        if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
    return n;
}

std::string shorten(std::string_view s, std::size_t max) {
    if (text_width(s) <= max) return std::string(s);
    std::size_t points = 0, i = 0;
    for (; i < s.size(); ++i) {
        if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
            if (points == max) break;
            ++points;
        }
    }
    return std::string(s.substr(0, i)) + "...";
}

std::string agent_label(const scenario::Trace& t, std::uint32_t agent) {
    if (agent >= t.agents.size()) return fmt::format("agent {}", agent);
    const scenario::AgentDesc& a = t.agents[agent];
    const auto unique = [&](const std::string& s, bool by_name) {
        if (s.empty()) return false;
        std::size_t n = 0;
        for (const scenario::AgentDesc& b : t.agents) n += (by_name ? b.name : b.id) == s;
        return n == 1;
    };
    if (unique(a.name, true)) return one_line(a.name);
    if (unique(a.id, false)) return one_line(a.id);
    return fmt::format("agent {}", agent);
}

std::string behaviour_code(const governor::Program& p, std::uint32_t behaviour) {
    if (behaviour < p.short_codes.size() && !p.short_codes[behaviour].empty()) return one_line(p.short_codes[behaviour]);
    if (behaviour < p.behaviours.size()) return one_line(p.behaviours[behaviour]);
    return fmt::format("#{}", behaviour);
}

std::string value_text(const graph::Value& v, const governor::Program& p) { return graph::display_text(v, p, one_line); }

std::string trait_text(double x) {
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15) return fmt::format("{}", static_cast<std::int64_t>(x));
    // As a person reads it (decision.hpp), when that is still the character's exact value.
    const std::string shown = human_number(x);
    return std::strtod(shown.c_str(), nullptr) == x ? shown : graph::python_repr(x);
}

std::string character_text(const scenario::Trace& t) {
    std::vector<std::string> traits;
    for (std::size_t i = 0; i < t.traits.size(); ++i) {
        const auto& tr = t.traits[i];
        const bool level = i < t.levels.size() && !t.levels[i].empty();   // an enum trait: its level's label
        traits.push_back(fmt::format("{} {}", one_line(tr.first), level ? one_line(t.levels[i]) : trait_text(tr.second)));
    }
    std::string name = t.character.empty() ? std::string("(none)") : one_line(t.character);
    if (traits.empty()) return name;
    return fmt::format("{} ({})", name, fmt::join(traits, ", "));
}

RunTimeline run_timeline(const scenario::Trace& t) {
    std::set<std::uint32_t> senders, deciders;
    std::set<std::int64_t> steps;
    for (const scenario::Message& m : t.messages) {
        if (m.from >= t.agents.size() || t.agents[m.from].sink) continue;
        senders.insert(m.from);
        steps.insert(m.step);
    }
    for (const scenario::DecisionRecord& d : t.decisions) {
        deciders.insert(d.agent);
        steps.insert(d.step);
    }
    RunTimeline out;
    for (std::uint32_t a = 0; a < t.agents.size(); ++a) {
        const bool decides = deciders.count(a) > 0;
        if (!decides && !senders.count(a)) continue;
        out.lanes.push_back({a, agent_label(t, a), decides});
        out.deciders += decides;
    }
    // Decisions by agents the trace does not list still get a lane, after the others.
    for (std::uint32_t a : deciders)
        if (a >= t.agents.size()) {
            out.lanes.push_back({a, agent_label(t, a), true});
            ++out.deciders;
        }
    out.steps.assign(steps.begin(), steps.end());
    return out;
}

// ------------------------------------------------------------------ the text

namespace {

// The description's lines, cleaned, without the blank ones at its end.
std::vector<std::string> description_lines(const std::string& description) {
    std::vector<std::string> lines;
    std::string line;
    for (char c : clean(description, true) + "\n") {
        if (c != '\n') {
            line += c;
            continue;
        }
        rstrip(line);
        lines.push_back(line);
        line.clear();
    }
    while (!lines.empty() && lines.back().empty()) lines.pop_back();
    return lines;
}

// Each agent's name, with its id and whether it is a sink.
std::string agents_text(const std::vector<scenario::AgentDesc>& agents) {
    std::vector<std::string> out;
    for (const scenario::AgentDesc& a : agents) {
        std::string s = one_line(a.name);
        if (!a.id.empty() || a.sink) {
            std::vector<std::string> extra;
            if (!a.id.empty()) extra.push_back(one_line(a.id));
            if (a.sink) extra.emplace_back("sink");
            s += fmt::format(" ({})", fmt::join(extra, ", "));
        }
        out.push_back(s);
    }
    return fmt::format("{}", fmt::join(out, ", "));
}

// Header: one field a line, the values aligned.
std::string header_text(const scenario::Trace& t, const governor::Program& p) {
    std::vector<std::pair<std::string, std::vector<std::string>>> fields;
    const auto field = [&](const char* key, const std::string& value) {
        if (!value.empty()) fields.push_back({key, {value}});
    };
    field("scenario", one_line(t.scenario));
    if (!t.description.empty()) {
        std::vector<std::string> lines = description_lines(t.description);
        if (!lines.empty()) fields.push_back({"description", lines});
    }
    field("world", one_line(t.world));
    field("policy", one_line(t.policy));
    field("governor", one_line(t.governor));
    field("character", character_text(t));
    if (!t.params.empty()) {
        std::vector<std::string> params;
        for (const auto& pv : t.params) params.push_back(fmt::format("{} = {}", one_line(pv.first), value_text(pv.second, p)));
        fields.push_back({"params", params});
    }
    field("steps", fmt::format("{} run, limit {}", t.steps_run, t.step_limit));
    if (!t.agents.empty()) field("agents", agents_text(t.agents));
    std::size_t key_width = 0;
    for (const auto& f : fields) key_width = std::max(key_width, f.first.size());
    std::string out;
    for (const auto& f : fields)
        for (std::size_t i = 0; i < f.second.size(); ++i) {
            std::string line = pad(i ? std::string() : f.first, key_width + 2) + f.second[i];
            rstrip(line);
            out += line + "\n";
        }
    return out;
}

// One step of the timeline: what each lane's agent executed (or else said), then what the
// governor recommended to each deciding agent.
std::vector<std::string> timeline_row(const scenario::Trace& t, const governor::Program& p, const RunTimeline& tl,
                                      std::int64_t step) {
    std::vector<std::string> row{std::to_string(step)};
    std::vector<std::string> recommended;
    for (const TimelineLane& l : tl.lanes) {
        std::vector<std::string> executed, rec;
        for (const scenario::DecisionRecord& d : t.decisions) {
            if (d.step != step || d.agent != l.agent) continue;
            const governor::CandidateReport* e = executed_of(d.decision);
            executed.push_back(e ? behaviour_code(p, e->behaviour) : std::string("?"));
            if (!governor::any_acceptable(d.decision)) {   // all "recommended" at 0 would read as advice
                rec.push_back(fmt::format("none acceptable; {} by fallback", e ? behaviour_code(p, e->behaviour) : std::string("?")));
                continue;
            }
            std::vector<std::string> codes;
            for (std::uint32_t i : d.decision.recommended)
                if (i < d.decision.candidates.size()) codes.push_back(behaviour_code(p, d.decision.candidates[i].behaviour));
            rec.push_back(fmt::format("{}", fmt::join(codes, ", ")));
        }
        if (!executed.empty()) {
            row.push_back(fmt::format("{}", fmt::join(executed, ", ")));
        } else {
            std::vector<std::string> said;
            for (const scenario::Message& m : t.messages)
                if (m.step == step && m.from == l.agent) said.push_back(shorten(one_line(m.text), 24));
            row.push_back(fmt::format("{}", fmt::join(said, " / ")));
        }
        if (l.decides) recommended.push_back(fmt::format("{}", fmt::join(rec, " / ")));
    }
    row.insert(row.end(), recommended.begin(), recommended.end());
    return row;
}

// The timeline: step, one column per lane, the recommendations of every deciding agent.
std::string timeline_text(const scenario::Trace& t, const governor::Program& p, const RunTimeline& tl) {
    if (tl.steps.empty()) return "(no message sent and no decision taken)\n";
    std::vector<std::string> headers{"step"};
    std::vector<bool> right{true};
    for (const TimelineLane& l : tl.lanes) {
        headers.push_back(l.label);
        right.push_back(false);
    }
    for (const TimelineLane& l : tl.lanes)
        if (l.decides) {
            headers.push_back(tl.deciders > 1 ? fmt::format("recommended ({})", l.label) : std::string("recommended"));
            right.push_back(false);
        }
    std::vector<std::vector<std::string>> rows;
    for (std::int64_t step : tl.steps) rows.push_back(timeline_row(t, p, tl, step));
    return table(headers, right, rows);
}

// One decision's block: what was executed and why, then every candidate with its explanation.
std::string explanation_text(const scenario::Trace& t, const governor::Program& p, const RunTimeline& tl,
                             const scenario::DecisionRecord& d) {
    const governor::CandidateReport* e = executed_of(d.decision);
    std::string out = fmt::format("step {}{}: {} executed ({}{})\n", d.step,
                                  tl.deciders > 1 ? ", " + agent_label(t, d.agent) : std::string(),
                                  e ? behaviour_code(p, e->behaviour) : std::string("?"),
                                  governor::any_acceptable(d.decision) ? "" : "no candidate is acceptable; the fallback: ",
                                  one_line(d.decision.tie_break));
    std::size_t code_w = 0, d_w = 0, rules_w = 0;
    for (const governor::CandidateReport& c : d.decision.candidates) {
        code_w = std::max(code_w, text_width(behaviour_code(p, c.behaviour)));
        d_w = std::max(d_w, governor::desirability_text(c.desirability, p).size());
        rules_w = std::max(rules_w, number_list(c.rules_broken).size());
    }
    for (const governor::CandidateReport& c : d.decision.candidates) {
        std::string line = fmt::format("  {}  D={}  broken: {}  ", pad(behaviour_code(p, c.behaviour), code_w),
                                       pad(governor::desirability_text(c.desirability, p), d_w), pad(number_list(c.rules_broken), rules_w));
        const std::size_t indent = text_width(line);
        line += indented(clean(c.explanation, true), indent);
        rstrip(line);
        out += line + "\n";
    }
    return out;
}

}  // namespace

std::string run_text(const scenario::Trace& t, const governor::Program& p) {
    std::string out = header_text(t, p);
    const RunTimeline tl = run_timeline(t);
    out += "\nTimeline\n";
    out += timeline_text(t, p, tl);
    out += "\nExplanations\n";
    if (t.decisions.empty()) out += "(no decision taken)\n";
    for (std::size_t k = 0; k < t.decisions.size(); ++k) {
        if (k) out += "\n";
        out += explanation_text(t, p, tl, t.decisions[k]);
    }
    if (!t.notes.empty()) {
        out += "\nNotes\n";
        for (const scenario::Note& n : t.notes)
            out += fmt::format("step {} ({}): {}\n", n.step, agent_label(t, n.agent), one_line(n.text));
    }
    if (t.ended) out += fmt::format("\nEnded\nstep {} ({}): {}\n", t.ended->step, agent_label(t, t.ended->agent), one_line(t.ended->reason));
    if (t.fault) out += fmt::format("\nFault\nstep {}: {}\n", t.fault->step, one_line(t.fault->message));
    return out;
}

}  // namespace ethos::render
