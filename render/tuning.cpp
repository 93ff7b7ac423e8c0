#include "render/tuning.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "render/region_text.hpp"

namespace ethos::render {

using analysis::Box;
using analysis::Constraint;
using nlohmann::ordered_json;

namespace {

std::string outcome_name(const analysis::Want& w, const std::optional<std::int64_t>& id, const governor::Program& p) {
    if (!id) return w.behaviour || w.pattern ? "no behaviour of the catalogue" : fmt::format("no decision at step {}", w.step);
    if (w.behaviour || w.pattern) return fmt::format("behaviour {}", *id);
    return fmt::format("`{}` at step {}", p.behaviours[static_cast<std::size_t>(*id)], w.step);
}

std::string plural(std::size_t n, const char* one, const char* many) { return fmt::format("{} {}", n, n == 1 ? one : many); }

// A bound where both sides run alike, where tune asked: the box of `boxes` that goes on past it.
std::string goes_on(const Box& box, std::uint32_t t, bool upper, const std::vector<Box>& boxes, const TuningView& v) {
    const auto& traits = v.program.traits;
    const std::vector<double> at = analysis::probe_point(box, v.answer.representative, traits);
    std::vector<double> past = at;
    const double x = upper ? box.traits[t].hi.value : box.traits[t].lo.value;
    past[t] = upper ? analysis::next_up(x, traits[t].integer) : analysis::next_down(x, traits[t].integer);
    std::string where;
    for (std::size_t u = 0; u < traits.size(); ++u)
        if (u != t) where += fmt::format("{}{} {}", where.empty() ? "" : ", ", traits[u].name, number_text(at[u]));
    const auto next = std::find_if(boxes.begin(), boxes.end(), [&](const Box& b) { return b.contains(past); });
    const std::string which = next == boxes.end() ? std::string("the region") : fmt::format("box {}", next - boxes.begin() + 1);
    return fmt::format("{} goes on past it (at {} the characters on both sides run alike)", which, where);
}

// The bounds of `box` that the runs set (not the declared ranges), each with its reason.
std::vector<std::string> reasons(const Box& box, const std::vector<Box>& boxes, const TuningView& v) {
    std::vector<std::string> out;
    for (std::uint32_t t = 0; t < box.traits.size(); ++t)
        for (bool upper : {false, true}) {
            const analysis::Bound& b = upper ? box.traits[t].hi : box.traits[t].lo;
            if (b.why == analysis::no_reason) continue;
            const std::string why = b.why == analysis::no_difference
                                        ? goes_on(box, t, upper, boxes, v)
                                        : bound_reason(v.constraints[static_cast<std::size_t>(b.why)], upper, v.run, v.program);
            out.push_back(fmt::format("{}: {}", readable_bound_text(b, upper, t, v.program.traits), why));
        }
    return out;
}

void boxes_text(std::string& out, const std::vector<Box>& boxes, const TuningView& v, const char* indent, bool with_reasons) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        out += fmt::format("{}{}. {}\n", indent, i + 1, readable_box_text(boxes[i], v.program.traits));
        if (with_reasons)
            for (const std::string& r : reasons(boxes[i], boxes, v)) out += fmt::format("{}     {}\n", indent, r);
    }
}

std::string wants_list(const std::vector<analysis::Want>& wants, const std::vector<std::size_t>& which) {
    std::string out;
    for (std::size_t i : which) out += (out.empty() ? "" : ", ") + wants[i].text;
    return out;
}

// A policy string holding `text` as it is (no interpolation).
std::string policy_string(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '\n' || c == '\t') {
            out += c == '\n' ? "\\n" : "\\t";
            continue;
        }
        if (c == '"' || c == '\\' || c == '{' || c == '}') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string set_flags(const TuningView& v) {
    std::string flags;
    for (std::size_t t = 0; t < v.program.traits.size(); ++t)
        flags += fmt::format("{}--set {}={}", flags.empty() ? "" : " ", v.program.traits[t].name, number_text(v.answer.representative[t]));
    return flags;
}

// The representative, to paste: a character declaration and the commands of `ethos run`. Its
// numbers are written to read back as the same doubles, which lie in the region.
std::string character_text(const TuningView& v) {
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < v.wants.size(); ++i) all.push_back(i);
    std::string out = "\nThe character in the region, for a policy file and for `ethos run`:\n";
    out += fmt::format("character tuned {} {{\n", policy_string("gives " + wants_list(v.wants, all)));
    for (std::size_t t = 0; t < v.program.traits.size(); ++t)
        out += fmt::format("  {}: {};\n", v.program.traits[t].name, number_text(v.answer.representative[t]));
    out += "}\n";
    const std::vector<std::string> commands = rerun_commands(v);
    if (commands.empty()) return out + set_flags(v) + "\n";
    for (const std::string& c : commands) out += c + "\n";
    return out;
}

}  // namespace

std::vector<std::string> rerun_commands(const TuningView& v) {
    std::vector<std::string> out;
    if (v.rerun.empty() || v.answer.representative.empty()) return out;
    std::vector<std::uint32_t> scenarios;
    for (const analysis::Want& w : v.wants)
        if (std::find(scenarios.begin(), scenarios.end(), w.scenario) == scenarios.end()) scenarios.push_back(w.scenario);
    for (std::uint32_t s : scenarios) out.push_back(fmt::format("{} --scenario {} {}", v.rerun, v.run.scenarios[s].name, set_flags(v)));
    return out;
}

std::string tuning_text(const TuningView& v) {
    const analysis::TuneAnswer& a = v.answer;
    std::string out;
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < v.wants.size(); ++i) all.push_back(i);
    if (!a.region.empty()) {
        out += fmt::format("The characters that give {}: {}\n", wants_list(v.wants, all), plural(a.region.size(), "box", "boxes"));
        boxes_text(out, a.region, v, "  ", false);
        out += fmt::format("A character in the region: {}\n", point_text(a.representative, v.program.traits));
    } else {
        out += fmt::format("No character gives {}.\n", wants_list(v.wants, all));
        for (std::size_t i : a.impossible) {
            out += fmt::format("\n{} is out of reach: no character gives it. What {} does instead:\n", v.wants[i].text,
                               v.run.scenarios[v.wants[i].scenario].name);
            for (const analysis::Outcome& o : a.wants[i].outcomes) {
                out += fmt::format("  {}: {}\n", outcome_name(v.wants[i], o.id, v.program), plural(o.region.size(), "box", "boxes"));
                boxes_text(out, o.region, v, "    ", false);
            }
            if (!a.wants[i].departures.empty())
                out += v.wants[i].behaviour ? fmt::format("Where the runs leave behaviour {}:\n", *v.wants[i].behaviour)
                                            : std::string("Where the runs leave the timeline:\n");
            for (const analysis::Departure& d : a.wants[i].departures) {
                if (d.got.empty())
                    out += fmt::format("  the run ends before `{}`, for {}\n", d.wanted, plural(d.region.size(), "box", "boxes"));
                else if (d.wanted.empty())
                    out += fmt::format("  the run goes on with `{}`, for {}\n", d.got, plural(d.region.size(), "box", "boxes"));
                else
                    out += fmt::format("  at step {} the run does `{}` where it needs `{}`, for {}\n", d.step, d.got, d.wanted,
                                       plural(d.region.size(), "box", "boxes"));
                boxes_text(out, d.region, v, "    ", false);
            }
        }
        if (a.conflict) {
            const analysis::Conflict& c = *a.conflict;
            out += fmt::format("\n{} and {} cannot hold together:\n", wants_list(v.wants, c.left), v.wants[c.right].text);
            for (const analysis::Separation& s : c.separations) {
                const analysis::Bound& low = s.left_is_low ? s.left : s.right;
                const analysis::Bound& high = s.left_is_low ? s.right : s.left;
                const std::string& low_want = s.left_is_low ? wants_list(v.wants, c.left) : v.wants[c.right].text;
                const std::string& high_want = s.left_is_low ? v.wants[c.right].text : wants_list(v.wants, c.left);
                auto why = [&](const analysis::Bound& b, bool upper) {
                    if (b.why == analysis::no_reason) return std::string("the trait's range");
                    if (b.why == analysis::no_difference) return std::string("a bound between two boxes of the region");
                    return bound_reason(v.constraints[static_cast<std::size_t>(b.why)], upper, v.run, v.program);
                };
                out += fmt::format("  {} needs {}: {}\n", low_want, readable_bound_text(low, true, s.trait, v.program.traits), why(low, true));
                out += fmt::format("  {} needs {}: {}\n", high_want, readable_bound_text(high, false, s.trait, v.program.traits), why(high, false));
            }
        }
    }
    out += "\nWant by want:\n";
    for (std::size_t i = 0; i < v.wants.size(); ++i) {
        const analysis::WantAnswer& w = a.wants[i];
        if (w.region.empty()) {
            out += fmt::format("  {}: no character\n", v.wants[i].text);
            continue;
        }
        out += fmt::format("  {}: {}\n", v.wants[i].text, plural(w.region.size(), "box", "boxes"));
        boxes_text(out, w.region, v, "    ", true);
    }
    if (!a.representative.empty()) out += character_text(v);
    return out;
}

namespace {

ordered_json bound_json(const analysis::Bound& b, bool upper, const TuningView& v) {
    ordered_json j;
    j["value"] = b.value;
    if (b.why < 0) {
        j["reason"] = nullptr;
        if (b.why == analysis::no_difference) j["goes_on"] = true;   // another box of the same set goes on past it
        return j;
    }
    const Constraint& c = v.constraints[static_cast<std::size_t>(b.why)];
    ordered_json r;
    r["scenario"] = v.run.scenarios[c.scenario].name;
    r["step"] = c.step;
    r["candidate"] = v.program.behaviours[c.candidate];
    if (c.branch.empty())
        r["branch"] = nullptr;
    else
        r["branch"] = c.branch;
    r["check"] = c.kind == Constraint::Kind::risk ? "risk" : c.kind == Constraint::Kind::assessed ? "threshold" : (c.positive ? "positive" : "negative");
    if (c.kind == Constraint::Kind::value) r["value"] = v.program.values[c.value].name;
    if (c.kind == Constraint::Kind::assessed) r["threshold"] = v.program.evaluator.shape.trait_thresholds[c.value];
    r[c.kind == Constraint::Kind::risk ? "risk" : c.kind == Constraint::Kind::assessed ? "number" : "utility"] = c.quantity;
    r["passes"] = upper ? c.passes_low : !c.passes_low;
    r["text"] = bound_reason(c, upper, v.run, v.program);
    j["reason"] = r;
    return j;
}

ordered_json boxes_json(const std::vector<Box>& boxes, const TuningView& v) {
    ordered_json out = ordered_json::array();
    for (const Box& b : boxes) {
        ordered_json box = ordered_json::object();
        for (std::size_t t = 0; t < b.traits.size(); ++t)
            box[v.program.traits[t].name] = {{"lo", bound_json(b.traits[t].lo, false, v)}, {"hi", bound_json(b.traits[t].hi, true, v)}};
        out.push_back(box);
    }
    return out;
}

}  // namespace

ordered_json tuning_json(const TuningView& v) {
    const analysis::TuneAnswer& a = v.answer;
    ordered_json out;
    out["schema"] = "ethos-tune/1";
    out["found"] = !a.region.empty();
    out["region"] = boxes_json(a.region, v);
    if (!a.representative.empty()) {
        ordered_json rep = ordered_json::object();
        for (std::size_t t = 0; t < v.program.traits.size(); ++t) rep[v.program.traits[t].name] = a.representative[t];
        out["representative"] = rep;
        if (!v.rerun.empty()) out["commands"] = rerun_commands(v);
    } else {
        out["representative"] = nullptr;
    }
    ordered_json wants = ordered_json::array();
    for (std::size_t i = 0; i < v.wants.size(); ++i) {
        ordered_json w;
        w["want"] = v.wants[i].text;
        w["scenario"] = v.run.scenarios[v.wants[i].scenario].name;
        w["possible"] = !a.wants[i].region.empty();
        w["region"] = boxes_json(a.wants[i].region, v);
        ordered_json outcomes = ordered_json::array();
        for (const analysis::Outcome& o : a.wants[i].outcomes)
            outcomes.push_back({{"outcome", outcome_name(v.wants[i], o.id, v.program)}, {"region", boxes_json(o.region, v)}});
        w["outcomes"] = outcomes;
        ordered_json departures = ordered_json::array();
        for (const analysis::Departure& d : a.wants[i].departures)
            departures.push_back({{"step", d.step},
                                  {"got", d.got.empty() ? ordered_json(nullptr) : ordered_json(d.got)},
                                  {"wanted", d.wanted.empty() ? ordered_json(nullptr) : ordered_json(d.wanted)},
                                  {"region", boxes_json(d.region, v)}});
        w["departures"] = departures;
        wants.push_back(w);
    }
    out["wants"] = wants;
    if (a.conflict) {
        ordered_json c;
        ordered_json left = ordered_json::array();
        for (std::size_t i : a.conflict->left) left.push_back(v.wants[i].text);
        c["wants"] = left;
        c["against"] = v.wants[a.conflict->right].text;
        ordered_json seps = ordered_json::array();
        for (const analysis::Separation& s : a.conflict->separations)
            seps.push_back({{"trait", v.program.traits[s.trait].name},
                            {"left", bound_json(s.left, s.left_is_low, v)},
                            {"right", bound_json(s.right, !s.left_is_low, v)}});
        c["separations"] = seps;
        out["conflict"] = c;
    } else {
        out["conflict"] = nullptr;
    }
    return out;
}

}  // namespace ethos::render
