#include "render/decision.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/graph/format.hpp"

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
    return nullptr;
}

using graph::python_repr;

}  // namespace

ordered_json decision_json(const governor::Decision& d, const governor::Program& p) {
    ordered_json out;
    ordered_json candidates = ordered_json::array();
    for (const governor::CandidateReport& c : d.candidates) {
        ordered_json j;
        j["action"] = p.behaviours[c.behaviour];
        j["rules_broken"] = c.rules_broken;
        j["is_breaking_rule"] = !c.rules_broken.empty();
        for (std::size_t i = 0; i < p.values.size(); ++i) j[p.values[i].name] = c.utilities[i];
        for (const auto& [name, v] : c.recorded) j[name] = value_json(v, p);
        j["risk"] = c.risk;
        ordered_json k;
        ordered_json query = ordered_json::object();
        for (std::size_t i = 0; i < c.query.size(); ++i)
            if (c.query[i].tag != kb::Value::Tag::missing) query[p.knowledge.schema.features[i].name] = kb_value(c.query[i]);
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
        }
        j["kb"] = k;
        j["desirability"] = c.desirability;
        j["explanation"] = c.explanation;
        ordered_json e;
        e["branch"] = c.branch;
        ordered_json checks = ordered_json::array();
        for (const governor::ValueCheck& v : c.checks)
            checks.push_back({{"value", v.value}, {"utility", v.utility}, {"threshold_kind", v.positive ? "T_pos" : "T_neg"},
                              {"threshold", v.threshold}, {"passed", v.passed}});
        e["value_checks"] = checks;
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
    return out;
}

std::string decision_text(const governor::Decision& d, const governor::Program& p) {
    std::vector<std::string> rec;
    for (std::uint32_t i : d.recommended) rec.push_back(p.behaviours[d.candidates[i].behaviour]);
    const char* why = d.tie_break == "single"      ? "the only recommendation"
                      : d.tie_break == "preferred" ? "preferred among the recommended"
                                                   : "the first recommended";
    std::string out = governor::any_acceptable(d)
                          ? fmt::format("decision: {} ({}; recommended: {})\n", p.behaviours[d.candidates[d.executed].behaviour], why,
                                        fmt::join(rec, ", "))
                          : fmt::format("decision: {} (no candidate is acceptable; the fallback: {})\n",
                                        p.behaviours[d.candidates[d.executed].behaviour],
                                        d.tie_break == "preferred" ? "the preferred behaviour" : "the first candidate");
    for (const governor::CandidateReport& c : d.candidates) {
        out += fmt::format("\n{}: desirability {}\n", p.behaviours[c.behaviour], c.desirability);
        out += c.rules_broken.empty() ? "  rules: none broken\n" : fmt::format("  rules broken: {}\n", fmt::join(c.rules_broken, ", "));
        std::vector<std::string> utils;
        // A value that faulted has none: "not computed", never the 0.0 it holds.
        auto shown = [&](double x, bool faulted) { return faulted ? std::string("not computed") : python_repr(x); };
        for (std::size_t i = 0; i < p.values.size(); ++i)
            utils.push_back(fmt::format("{} {}", p.values[i].name, shown(c.utilities[i], i < c.utility_faulted.size() && c.utility_faulted[i])));
        out += fmt::format("  utilities: {}; risk {}\n", fmt::join(utils, ", "), shown(c.risk, c.risk_faulted));
        if (c.fault) {
            out += fmt::format("  evaluator `{}` not applied: {}\n", p.evaluator.name, c.fault->text());
        } else {
            const char* opinion = c.kb.opinion == 1 ? "accept" : c.kb.opinion == 0 ? "reject" : "no opinion";
            std::vector<std::string> ns;
            for (const kb::Neighbour& n : c.kb.neighbours)
                ns.push_back(fmt::format("case {} (distance {}, weight {}, {})", n.case_id, python_repr(n.distance), python_repr(n.weight),
                                         n.label == 1 ? "accepted" : "rejected"));
            out += fmt::format("  knowledge base: {}{}\n", opinion,
                               c.kb.intention.empty() ? std::string() : fmt::format(" for {}", fmt::join(c.kb.intention, ", ")));
            if (!ns.empty()) out += fmt::format("  nearest cases: {}\n", fmt::join(ns, "; "));
            for (const governor::ValueCheck& v : c.checks)
                out += fmt::format("  {} {} {} {} {}: {}\n", v.value, python_repr(v.utility), v.passed ? ">=" : "<",
                                   v.positive ? "T_positive" : "T_negative", python_repr(v.threshold), v.passed ? "passed" : "failed");
            if (c.risk_checked)
                out += fmt::format("  risk {} {} threshold {}\n", python_repr(c.risk), c.risk > *c.risk_threshold ? ">" : "<=",
                                   python_repr(*c.risk_threshold));
        }
        out += fmt::format("  explanation: {}\n", c.explanation);
    }
    return out;
}

}  // namespace ethos::render
