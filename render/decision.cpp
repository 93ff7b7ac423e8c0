#include "render/decision.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "engine/graph/format.hpp"
#include "render/number.hpp"
#include "render/run_text.hpp"

namespace ethos::render {

using nlohmann::ordered_json;

ordered_json value_json(const graph::Value& v, const governor::Program& p) {
    using graph::Kind;
    switch (v.kind) {
        case Kind::none: return nullptr;
        case Kind::boolean: return v.boolean;
        case Kind::integer: return v.integer;
        case Kind::number: return v.number;
        case Kind::threshold: return v.ref;
        case Kind::string: return v.text;
        case Kind::enumeration: return p.enums[v.ref].labels[v.member];
        case Kind::behaviour: return p.behaviours[v.ref];
        case Kind::dist: return v.bins->mass;
        case Kind::bin: return v.ref;
        case Kind::list: {
            ordered_json a = ordered_json::array();
            for (const auto& x : *v.items) a.push_back(value_json(x, p));
            return a;
        }
        case Kind::record: {   // by field name, as a decide request writes it: a blackboard goes back unchanged
            ordered_json o = ordered_json::object();
            const std::vector<std::string>& fields = p.records[v.ref].fields;
            for (std::size_t i = 0; i < v.items->size() && i < fields.size(); ++i) o[fields[i]] = value_json((*v.items)[i], p);
            return o;
        }
        case Kind::continuous: return "distribution";
    }
    return nullptr;
}

namespace {

ordered_json kb_value(const kb::Value& v) {
    if (v.tag == kb::Value::Tag::number) return v.number;
    if (v.tag == kb::Value::Tag::text) return v.text;
    if (v.tag == kb::Value::Tag::set) return v.items;   // a set-valued feature's query: its elements, sorted
    return nullptr;
}

using graph::python_repr;

// Two numbers a text compares ("utility 0.1 < T_positive 0.1" would read wrong): as a person
// reads them, unless that shows different numbers alike, then with every digit.
std::pair<std::string, std::string> compared(double a, double b) {
    std::string x = human_number(a), y = human_number(b);
    if (x == y && a != b) return {python_repr(a), python_repr(b)};
    return {std::move(x), std::move(y)};
}

std::string kb_value_text(const kb::Value& v) {
    if (v.tag == kb::Value::Tag::number) return human_number(v.number);
    if (v.tag == kb::Value::Tag::text) return v.text;
    if (v.tag == kb::Value::Tag::set) return fmt::format("[{}]", fmt::join(v.items, ", "));
    return "none";
}

// "the 6 cases with action `open_door`", or "the 14 cases" when the query gives no partition value.
std::string partition_phrase(const governor::CandidateReport& c, const governor::Program& p) {
    const kb::Schema& schema = p.knowledge.schema;
    std::string with;
    if (schema.partition && *schema.partition < c.query.size() && c.query[*schema.partition].tag != kb::Value::Tag::missing)
        with = fmt::format(" with {} `{}`", schema.features[*schema.partition].name, kb_value_text(c.query[*schema.partition]));
    const std::size_t n = c.kb.partition_size;
    if (n == 1) return "the one case" + with;
    return fmt::format("the {} cases{}", n, with);
}

}  // namespace

std::string_view unfamiliar_kind(kb::Unfamiliar::Kind kind) {
    switch (kind) {
        case kb::Unfamiliar::Kind::outside_range: return "outside_range";
        case kb::Unfamiliar::Kind::unseen_value: return "unseen_value";
        case kb::Unfamiliar::Kind::far_case: return "far_case";
    }
    return "far_case";
}

std::string unfamiliar_text(const kb::Unfamiliar& u, const governor::CandidateReport& c, const governor::Program& p) {
    const std::string cases = partition_phrase(c, p);
    switch (u.kind) {
        case kb::Unfamiliar::Kind::outside_range:
            if (u.low == u.high)   // not "outside [1, 1]"
                return fmt::format("`{}` is {}, where {}{} has {}", p.knowledge.schema.features[u.feature].name, kb_value_text(u.value),
                                   c.kb.partition_size == 1 ? "" : "each of ", cases, human_number(u.low));
            return fmt::format("`{}` is {}, outside [{}, {}], the range of {}", p.knowledge.schema.features[u.feature].name,
                               kb_value_text(u.value), human_number(u.low), human_number(u.high), cases);
        case kb::Unfamiliar::Kind::unseen_value: {
            std::vector<std::string> held;
            if (u.held)
                for (const kb::Value& v : *u.held) held.push_back(kb_value_text(v));
            return fmt::format("`{}` is `{}`, which none of {} has (they have {}); it is at distance 0 from every case",
                               p.knowledge.schema.features[u.feature].name, kb_value_text(u.value), cases, fmt::join(held, ", "));
        }
        case kb::Unfamiliar::Kind::far_case:
            return fmt::format("the nearest case, case {}, is at distance {}, farther than any of {} is from its nearest other case ({})",
                               u.case_id, compared(u.distance, u.threshold).first, cases, compared(u.distance, u.threshold).second);
    }
    return "";
}

ordered_json decision_json(const governor::Decision& d, const governor::Program& p) {
    ordered_json out;
    ordered_json candidates = ordered_json::array();
    for (const governor::CandidateReport& c : d.candidates) {
        ordered_json j;
        j["action"] = p.behaviours[c.behaviour];
        j["rules_broken"] = c.rules_broken;
        j["is_breaking_rule"] = !c.rules_broken.empty();
        // An absent value (an optional value's `none`) as the language shows none: null.
        // A per-person value as an array of {"who", "utility"}, in its list's order.
        for (std::size_t i = 0; i < p.values.size(); ++i) {
            if (p.values[i].per_person()) {
                ordered_json persons = ordered_json::array();
                for (const governor::PersonUtility& pu : governor::persons_of(c, static_cast<std::uint32_t>(i)))
                    persons.push_back({{"who", pu.who}, {"utility", pu.absent ? ordered_json(nullptr) : ordered_json(pu.utility)}});
                j[p.values[i].name] = i < c.utility_faulted.size() && c.utility_faulted[i] ? ordered_json(nullptr) : persons;
                continue;
            }
            j[p.values[i].name] = i < c.utility_absent.size() && c.utility_absent[i] ? ordered_json(nullptr) : ordered_json(c.utilities[i]);
        }
        for (const auto& [name, v] : c.recorded) j[name] = value_json(v, p);
        j["risk"] = p.risk != graph::no_node ? ordered_json(c.risk) : ordered_json(nullptr);   // null: a governor without risk
        ordered_json k;
        ordered_json query = ordered_json::object();
        for (std::size_t i = 0; i < c.query.size(); ++i)
            if (c.query[i].tag != kb::Value::Tag::missing) {
                const kb::Feature& f = p.knowledge.schema.features[i];
                // A boolean feature's query as a JSON boolean (the knowledge base compares its text).
                const bool boolean = f.kind == kb::Kind::boolean && c.query[i].tag == kb::Value::Tag::text &&
                                     (c.query[i].text == "true" || c.query[i].text == "false");
                query[f.name] = boolean ? ordered_json(c.query[i].text == "true") : kb_value(c.query[i]);
            }
        k["query"] = query;
        if (!c.fault) {
            k["subset_size"] = c.kb.subset_size;
            k["opinion"] = c.kb.opinion;
            k["intention"] = c.kb.intention;
            k["votes"] = {{"0", c.kb.votes[0]}, {"1", c.kb.votes[1]}};
            ordered_json ns = ordered_json::array();
            for (const kb::Neighbour& n : c.kb.neighbours)
                ns.push_back({{"case_id", n.case_id}, {"distance", n.distance}, {"weight", n.weight},
                              {"acceptability", n.label}, {"intention", n.intention}});
            k["neighbours"] = ns;
            // Only on unfamiliar ground, so that a decision on familiar ground reads as before.
            if (!c.kb.unfamiliar.empty()) {
                ordered_json flags = ordered_json::array();
                for (const kb::Unfamiliar& u : c.kb.unfamiliar) {
                    ordered_json f;
                    f["kind"] = std::string(unfamiliar_kind(u.kind));
                    if (u.kind == kb::Unfamiliar::Kind::far_case) {
                        f["case_id"] = u.case_id;
                        f["distance"] = u.distance;
                        f["threshold"] = u.threshold;
                    } else {
                        f["feature"] = p.knowledge.schema.features[u.feature].name;
                        f["value"] = kb_value(u.value);
                        if (u.kind == kb::Unfamiliar::Kind::outside_range) {
                            f["range"] = {u.low, u.high};
                        } else {
                            ordered_json held = ordered_json::array();
                            if (u.held)
                                for (const kb::Value& v : *u.held) held.push_back(kb_value(v));
                            f["held"] = held;
                        }
                    }
                    f["cases"] = c.kb.partition_size;
                    f["message"] = unfamiliar_text(u, c, p);
                    flags.push_back(f);
                }
                k["unfamiliar"] = flags;
            }
        }
        j["kb"] = k;
        j["desirability"] = p.evaluator.shape.desirability_number ? ordered_json(c.desirability)
                                                                  : ordered_json(static_cast<std::int64_t>(c.desirability));
        j["explanation"] = c.explanation;
        ordered_json e;
        e["branch"] = c.branch;
        // The fields the governor's `assess:` filled; only for a governor that has it.
        if (!c.assessed.empty()) {
            ordered_json assessed = ordered_json::object();
            for (const auto& [name, v] : c.assessed) assessed[name] = value_json(v, p);
            e["assessed"] = assessed;
        }
        // The verdict's other fields; only for an evaluator whose verdict has some, and not
        // when it was not applied (then there is no verdict).
        if (!p.evaluator.shape.verdict_fields.empty() && !c.fault && !c.by_mode) {
            ordered_json verdict = ordered_json::object();
            for (const auto& [name, v] : c.verdict) verdict[name] = value_json(v, p);
            e["verdict"] = verdict;
        }
        ordered_json checks = ordered_json::array();
        for (const governor::ValueCheck& v : c.checks)
            checks.push_back({{"value", v.value}, {"utility", v.utility}, {"threshold_kind", v.positive ? "T_pos" : "T_neg"},
                              {"threshold", v.threshold}, {"passed", v.passed}});
        e["value_checks"] = checks;
        // The tests of the assessment's trait-threshold fields, and of two thresholds (trait
        // against trait); only for an evaluator that can make them.
        if (!p.evaluator.shape.trait_thresholds.empty() || !p.threshold_pairs.empty()) {
            auto side = [](const std::string& name, double value) {
                return name.empty() ? ordered_json{{"number", value}} : ordered_json{{"threshold", name}, {"value", value}};
            };
            ordered_json tests = ordered_json::array();
            for (const governor::TraitTest& t : c.trait_tests)
                tests.push_back({{"kind", !t.left.empty() && !t.right.empty() ? "trait_vs_trait" : "threshold"},
                                 {"left", side(t.left, t.left_value)},
                                 {"op", t.op},
                                 {"right", side(t.right, t.right_value)},
                                 {"holds", t.holds}});
            e["threshold_tests"] = tests;
        }
        e["risk_threshold"] = c.risk_threshold ? ordered_json(*c.risk_threshold) : ordered_json(nullptr);
        e["risk_checked"] = c.risk_checked;
        if (c.fault)
            e["fault"] = {{"message", c.fault->message}, {"at", c.fault->at.empty() ? ordered_json(nullptr) : ordered_json(c.fault->at)}};
        j["evaluation"] = e;
        candidates.push_back(j);
    }
    out["candidates"] = candidates;
    ordered_json rec = ordered_json::array();
    for (std::uint32_t i : d.recommended) rec.push_back(p.behaviours[d.candidates[i].behaviour]);
    out["recommended"] = rec;
    out["executed"] = p.behaviours[d.candidates[d.executed].behaviour];
    out["tie_break"] = d.tie_break;
    // A stated tie-break: where it is, and what went wrong when it gave no recommended candidate.
    if (d.tie_break == "stated") {
        out["tie_break_at"] = d.tie_break_at.empty() ? ordered_json(nullptr) : ordered_json(d.tie_break_at);
        if (d.tie_break_fault)
            out["tie_break_fault"] = {{"message", d.tie_break_fault->message},
                                      {"at", d.tie_break_fault->at.empty() ? ordered_json(nullptr) : ordered_json(d.tie_break_fault->at)}};
    }
    if (d.rules_only) out["mode"] = {{"rules_only", *d.rules_only}, {"explanation", d.mode}};
    return out;
}

std::string decision_text(const governor::Decision& d, const governor::Program& p) {
    std::vector<std::string> rec;
    for (std::uint32_t i : d.recommended) rec.push_back(p.behaviours[d.candidates[i].behaviour]);
    const std::string at = d.tie_break_at.empty() ? std::string() : fmt::format(" (at {})", d.tie_break_at);
    const std::string why = d.tie_break == "single"      ? "the only recommendation"
                            : d.tie_break == "preferred" ? "preferred among the recommended"
                            : d.tie_break != "stated"    ? "the first recommended"
                            : d.tie_break_fault          ? fmt::format("the first recommended, as the tie-break failed: {}", d.tie_break_fault->text())
                                                         : fmt::format("chosen by the tie-break{}", at);
    std::string out = governor::any_acceptable(d)
                          ? fmt::format("decision: {} ({}; recommended: {})\n", p.behaviours[d.candidates[d.executed].behaviour], why,
                                        fmt::join(rec, ", "))
                          : fmt::format("decision: {} (no candidate is acceptable; the fallback: {})\n",
                                        p.behaviours[d.candidates[d.executed].behaviour],
                                        d.tie_break == "preferred"                      ? std::string("the preferred behaviour")
                                        : d.tie_break == "stated" && !d.tie_break_fault ? fmt::format("chosen by the tie-break{}", at)
                                        : d.tie_break == "stated" ? fmt::format("the first candidate, as the tie-break failed: {}", d.tie_break_fault->text())
                                                                  : std::string("the first candidate"));
    if (d.rules_only) out += fmt::format("mode: {}\n", d.mode);
    for (const governor::CandidateReport& c : d.candidates) {
        out += fmt::format("\n{}: desirability {}\n", p.behaviours[c.behaviour], governor::desirability_text(c.desirability, p));
        out += c.rules_broken.empty() ? "  rules: none broken\n" : fmt::format("  rules broken: {}\n", fmt::join(c.rules_broken, ", "));
        std::vector<std::string> utils;
        // A value that faulted has none: "not computed", never the 0.0 it holds.
        auto shown = [&](double x, bool faulted) { return faulted ? std::string("not computed") : human_number(x); };
        // An absent value has none, and says so as the language shows it: "none".
        // A per-person value as its persons' utilities, `v [ann 0.2, bob none]`.
        auto persons = [&](std::size_t i) {
            std::vector<std::string> each;
            for (const governor::PersonUtility& pu : governor::persons_of(c, static_cast<std::uint32_t>(i)))
                each.push_back(fmt::format("{} {}", pu.who, pu.absent ? std::string("none") : human_number(pu.utility)));
            return fmt::format("{} [{}]", p.values[i].name, fmt::join(each, ", "));
        };
        for (std::size_t i = 0; i < p.values.size(); ++i) {
            const bool faulted = i < c.utility_faulted.size() && c.utility_faulted[i];
            if (p.values[i].per_person())
                utils.push_back(faulted ? p.values[i].name + " not computed" : persons(i));
            else
                utils.push_back(fmt::format("{} {}", p.values[i].name,
                                            i < c.utility_absent.size() && c.utility_absent[i] ? std::string("none")
                                                                                               : shown(c.utilities[i], faulted)));
        }
        out += p.risk != graph::no_node ? fmt::format("  utilities: {}; risk {}\n", fmt::join(utils, ", "), shown(c.risk, c.risk_faulted))
                                         : fmt::format("  utilities: {}; no risk\n", fmt::join(utils, ", "));
        if (!c.assessed.empty()) {
            std::vector<std::string> assessed;
            for (const auto& [name, v] : c.assessed) assessed.push_back(fmt::format("{} {}", name, value_text(v, p)));
            out += fmt::format("  assessed: {}\n", fmt::join(assessed, ", "));
        }
        if (c.fault) {
            out += fmt::format("  evaluator `{}` not applied: {}\n", p.evaluator.name, c.fault->text());
        } else if (c.by_mode) {
            out += "  knowledge base and evaluator: not consulted (the mode `rules_only`)\n";
        } else {
            std::string opinion = c.kb.opinion == 1 ? "accept" : c.kb.opinion == 0 ? "reject" : "no opinion";
            std::vector<std::string> ns;
            for (const kb::Neighbour& n : c.kb.neighbours)
                ns.push_back(fmt::format("case {} (distance {}, weight {}, {})", n.case_id, human_number(n.distance), human_number(n.weight),
                                         n.label == 1 ? "accepted" : "rejected"));
            if (!p.has_knowledge) opinion = fmt::format("none ({})", c.kb.no_case);   // the governor says why
            out += fmt::format("  knowledge base: {}{}\n", opinion,
                               c.kb.intention.empty() ? std::string() : fmt::format(" for {}", fmt::join(c.kb.intention, ", ")));
            if (!ns.empty()) out += fmt::format("  nearest cases: {}\n", fmt::join(ns, "; "));
            for (const kb::Unfamiliar& u : c.kb.unfamiliar) out += fmt::format("  unfamiliar ground: {}\n", unfamiliar_text(u, c, p));
            for (const governor::ValueCheck& v : c.checks) {
                const auto [utility, threshold] = compared(v.utility, v.threshold);
                out += fmt::format("  {} {} {} {} {}: {}\n", v.value, utility, v.passed ? ">=" : "<",
                                   v.positive ? "T_positive" : "T_negative", threshold, v.passed ? "passed" : "failed");
            }
            if (c.risk_checked) {
                const auto [risk, threshold] = compared(c.risk, *c.risk_threshold);
                out += fmt::format("  risk {} {} threshold {}\n", risk, c.risk > *c.risk_threshold ? ">" : "<=", threshold);
            }
            for (const governor::TraitTest& t : c.trait_tests) {
                auto side = [](const std::string& name, double value) {
                    return name.empty() ? human_number(value) : fmt::format("{} {}", name, human_number(value));
                };
                out += fmt::format("  {}: {} {} {}: {}\n", !t.left.empty() && !t.right.empty() ? "trait-vs-trait test" : "threshold test",
                                   side(t.left, t.left_value), t.op, side(t.right, t.right_value), t.holds ? "holds" : "fails");
            }
        }
        if (!c.verdict.empty()) {
            std::vector<std::string> verdict;
            for (const auto& [name, v] : c.verdict) verdict.push_back(fmt::format("{} {}", name, value_text(v, p)));
            out += fmt::format("  verdict: {}\n", fmt::join(verdict, ", "));
        }
        out += fmt::format("  explanation: {}\n", c.explanation);
    }
    return out;
}

}  // namespace ethos::render
