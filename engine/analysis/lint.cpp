#include "engine/analysis/lint.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <unordered_map>
#include <map>
#include <set>
#include <tuple>
#include <type_traits>

#include "engine/graph/evaluator.hpp"

namespace ethos::analysis {

namespace {

// Every decision of every run, once per run; runs share their first decisions, so a decision
// point (scenario, step) may repeat with the same or a different blackboard.
template <typename F>
void each_decision(const std::vector<Exploration>& explorations, F&& f) {
    for (const Exploration& ex : explorations)
        for (const Leaf& leaf : ex.leaves)
            for (const scenario::DecisionRecord& d : leaf.trace.decisions) f(ex.scenario, leaf, d);
}

std::vector<double> traits_of(const scenario::Trace& trace) {
    std::vector<double> out;
    for (const auto& [name, value] : trace.traits) out.push_back(value);
    return out;
}

void rules_never_fired(const LintInput& in, std::vector<Finding>& out) {
    const auto& rules = in.program.rules;
    std::vector<bool> fired(rules.size(), false);
    each_decision(in.explorations, [&](std::uint32_t, const Leaf&, const scenario::DecisionRecord& d) {
        for (const governor::CandidateReport& c : d.decision.candidates)
            for (std::int64_t id : c.rules_broken)
                for (std::size_t r = 0; r < rules.size(); ++r)
                    if (rules[r].id == id) fired[r] = true;
    });
    // For a rule that never fired: whether its condition ever held, i.e. whether only complying
    // candidates were proposed when it did, or it never applied at all.
    graph::Evaluator eval(in.program);
    std::vector<std::set<Site>> held(rules.size());
    each_decision(in.explorations, [&](std::uint32_t scenario, const Leaf& leaf, const scenario::DecisionRecord& d) {
        eval.begin_decision(d.blackboard, traits_of(leaf.trace));
        for (const governor::CandidateReport& c : d.decision.candidates) {
            eval.begin_candidate(c.behaviour);
            for (std::size_t r = 0; r < rules.size(); ++r) {
                if (fired[r]) continue;
                bool when = true;
                if (rules[r].when != graph::no_node) {
                    const graph::Value v = eval.eval(rules[r].when);
                    when = !eval.fault() && v.boolean;
                    eval.clear_fault();
                }
                if (when) held[r].insert({scenario, d.step});
            }
        }
    });
    for (std::size_t r = 0; r < rules.size(); ++r) {
        if (fired[r]) continue;
        RuleNeverFires f{static_cast<std::uint32_t>(r), held[r].size(), std::nullopt};
        if (!held[r].empty()) f.first_hold = *held[r].begin();
        out.emplace_back(f);
    }
}

void never_recommended(const LintInput& in, std::vector<Finding>& out) {
    for (std::uint32_t b = 0; b < in.log.proposed.size(); ++b)
        if (!in.log.proposed[b].empty() && !in.log.recommended[b])
            out.emplace_back(NeverRecommended{b, in.log.proposed[b].size(), in.log.proposed[b].front()});
}

void coverage_holes(const LintInput& in, double limit, std::vector<Finding>& out) {
    if (!in.cases) return;
    // Runs repeat their shared decisions: one finding per distinct query outcome, in site order.
    std::map<std::tuple<Site, std::uint32_t, double, std::size_t>, CoverageHole> holes;
    each_decision(in.explorations, [&](std::uint32_t scenario, const Leaf&, const scenario::DecisionRecord& d) {
        for (const governor::CandidateReport& c : d.decision.candidates) {
            // A candidate that failed before the case base was consulted made no query, nor did one
            // the governor's mode `rules_only` left to the rules alone.
            if ((c.fault && c.kb.neighbours.empty()) || c.by_mode) continue;
            CoverageHole h{{scenario, d.step}, c.behaviour, std::nullopt, std::nullopt};
            if (!c.kb.neighbours.empty()) {
                if (!(c.kb.neighbours.front().distance > limit)) continue;
                h.distance = c.kb.neighbours.front().distance;
                h.nearest = c.kb.neighbours.front().index;
            }
            // No eligible case sorts after every distance.
            holes.emplace(std::tuple{h.at, c.behaviour, h.distance.value_or(1e308), h.nearest.value_or(0)}, h);
        }
    });
    for (const auto& [key, h] : holes) out.emplace_back(h);
}

// Two cases are the same to the retriever when every feature it compares has the same value: the
// key of a case is those values, so that cases alike fall together in one pass (a pairwise scan
// took minutes on a case base of 200,000 rows).
std::string feature_key(const kb::CaseBase& base, const kb::Case& c) {
    std::string key;
    for (std::size_t f = 0; f < base.schema.features.size(); ++f) {
        if (kb::entry(base.schema.features[f].kind).metric == kb::Metric::none) continue;
        const kb::Value& v = c.features[f];
        key += static_cast<char>(v.tag);
        if (v.tag == kb::Value::Tag::number) {
            const double x = v.number == 0 ? 0.0 : v.number;   // -0.0 and 0.0 compare equal
            key.append(reinterpret_cast<const char*>(&x), sizeof x);
        } else if (v.tag == kb::Value::Tag::text) {
            const auto size = static_cast<std::uint32_t>(v.text.size());
            key.append(reinterpret_cast<const char*>(&size), sizeof size);
            key += v.text;
        } else if (v.tag == kb::Value::Tag::set) {   // a set-valued feature: its elements, sorted
            for (const std::string& item : v.items) {
                const auto size = static_cast<std::uint32_t>(item.size());
                key.append(reinterpret_cast<const char*>(&size), sizeof size);
                key += item;
            }
        }
    }
    return key;
}

// Each case whose features equal an earlier case's of the other label, with the first such case.
void contradictory_cases(const LintInput& in, std::vector<Finding>& out) {
    if (!in.cases) return;
    const auto& cases = in.cases->cases;
    std::unordered_map<std::string, std::array<std::size_t, 2>> first;   // key → first case with label 0, 1
    constexpr std::size_t none = static_cast<std::size_t>(-1);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        auto [it, fresh] = first.try_emplace(feature_key(*in.cases, cases[i]), std::array<std::size_t, 2>{none, none});
        const int label = cases[i].label == 1 ? 1 : 0;
        if (const std::size_t other = it->second[1 - label]; other != none) out.emplace_back(ContradictoryCases{other, i});
        if (it->second[label] == none) it->second[label] = i;
    }
}

// Per categorical feature, the values some case has and no query of any run has, each with its
// cases, in the order of their first case.
void unqueried_values(const LintInput& in, std::vector<Finding>& out) {
    if (!in.cases) return;
    const auto& features = in.cases->schema.features;
    using Key = std::tuple<kb::Value::Tag, std::string, double>;
    auto key = [](const kb::Value& v) { return Key{v.tag, v.text, v.tag == kb::Value::Tag::number ? v.number : 0.0}; };
    std::vector<std::set<Key>> queried(features.size());
    each_decision(in.explorations, [&](std::uint32_t, const Leaf&, const scenario::DecisionRecord& d) {
        for (const governor::CandidateReport& c : d.decision.candidates)
            for (std::size_t f = 0; f < c.query.size() && f < features.size(); ++f)
                if (c.query[f].tag != kb::Value::Tag::missing) queried[f].insert(key(c.query[f]));
    });
    for (std::size_t f = 0; f < features.size(); ++f) {
        if (features[f].kind != kb::Kind::categorical) continue;
        std::map<Key, std::size_t> found;   // value → its finding in `out`
        for (std::size_t i = 0; i < in.cases->cases.size(); ++i) {
            const kb::Value& v = in.cases->cases[i].features[f];
            if (v.tag == kb::Value::Tag::missing || (v.tag == kb::Value::Tag::text && v.text == kb::null_category) ||
                queried[f].contains(key(v)))
                continue;
            const auto [it, fresh] = found.try_emplace(key(v), out.size());
            if (fresh) out.emplace_back(UnqueriedValue{f, v, {}});
            std::get<UnqueriedValue>(out[it->second]).cases.push_back(i);
        }
    }
}

// The characters a hair from another behaviour: along each trait (the others kept), the nearest
// point within the margin, below and above, whose leaf has another timeline.
void near_breakpoints(const LintInput& in, double margin, std::vector<Finding>& out) {
    const auto& traits = in.program.traits;
    for (std::uint32_t ch = 0; ch < in.program.characters.size(); ++ch) {
        std::vector<double> point = in.program.characters[ch].traits;
        if (!in.space.contains(point)) continue;   // a trait of it was fixed at another value
        for (const Exploration& ex : in.explorations) {
            std::vector<double> at = point;
            for (std::size_t t = 0; t < traits.size(); ++t)   // the scenario's own settings
                if (ex.space.traits[t].lo.value == ex.space.traits[t].hi.value) at[t] = ex.space.traits[t].lo.value;
            const Leaf* home = nullptr;
            for (const Leaf& leaf : ex.leaves)
                for (const Box& b : leaf.region)
                    if (b.contains(at)) home = &leaf;
            if (!home) continue;
            for (std::uint32_t t = 0; t < traits.size(); ++t) {
                if (ex.space.traits[t].lo.value == ex.space.traits[t].hi.value) continue;
                const double x = at[t];
                // The nearest other-timeline bound below and above: (gap, bound, leaf).
                std::optional<std::tuple<double, Bound, const Leaf*>> below, above;
                for (const Leaf& leaf : ex.leaves) {
                    if (leaf.timeline == home->timeline) continue;
                    for (const Box& b : leaf.region) {
                        bool others = true;
                        for (std::size_t u = 0; u < traits.size() && others; ++u)
                            if (u != t && !b.traits[u].contains(at[u])) others = false;
                        if (!others) continue;
                        const Interval& i = b.traits[t];
                        if (i.hi.value < x && x - i.hi.value <= margin && (!below || x - i.hi.value < std::get<0>(*below)))
                            below = std::tuple{x - i.hi.value, i.hi, &leaf};
                        if (i.lo.value > x && i.lo.value - x <= margin && (!above || i.lo.value - x < std::get<0>(*above)))
                            above = std::tuple{i.lo.value - x, i.lo, &leaf};
                    }
                }
                if (below) {
                    const auto& [gap, bound, leaf] = *below;
                    out.emplace_back(NearBreakpoint{ch, ex.scenario, t, bound.value, bound.why, false, home->timeline, leaf->timeline});
                }
                if (above) {
                    const auto& [gap, bound, leaf] = *above;
                    out.emplace_back(NearBreakpoint{ch, ex.scenario, t, next_down(bound.value, traits[t].integer), bound.why, true,
                                                    home->timeline, leaf->timeline});
                }
            }
        }
    }
}

// The policy's allow of a finding: the same code, on the same subject.
std::optional<std::uint32_t> allow_of(const governor::Program& p, const Finding& f) {
    const std::string subject = std::visit(
        [&](const auto& x) -> std::string {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, RuleNeverFires>) return std::to_string(p.rules[x.rule].id);
            else if constexpr (std::is_same_v<T, NeverRecommended>) return p.behaviours[x.behaviour];
            else if constexpr (std::is_same_v<T, CoverageHole> || std::is_same_v<T, ContradictoryCases> ||
                               std::is_same_v<T, UnqueriedValue>)
                return p.knowledge.name;
            else if constexpr (std::is_same_v<T, NearBreakpoint>) return p.characters[x.character].name;
            else return {};   // about an allow: only `--allow` accepts it
        },
        f);
    const std::string_view code = code_of(f);
    for (std::uint32_t a = 0; a < p.allows.size(); ++a)
        if (p.allows[a].code == code && p.allows[a].name == subject && !subject.empty()) return a;
    return std::nullopt;
}

bool listed(const std::vector<std::string>& codes, std::string_view code) {
    return std::find(codes.begin(), codes.end(), code) != codes.end();
}

}  // namespace

std::string_view code_of(const Finding& f) {
    static constexpr std::array<std::string_view, std::variant_size_v<Finding>> codes{"L001", "L002", "L003", "L004",
                                                                                     "L005", "L006", "L007", "L008"};
    return codes[f.index()];
}

RecommendationLog::RecommendationLog(std::size_t behaviours) : proposed(behaviours), recommended(behaviours, false) {}

void RecommendationLog::record(std::uint32_t scenario, const scenario::DecisionRecord& at, const governor::Decision& cell) {
    const Site site{scenario, at.step};
    for (const governor::CandidateReport& c : cell.candidates) {
        auto& sites = proposed[c.behaviour];
        const auto it = std::lower_bound(sites.begin(), sites.end(), site);
        if (it == sites.end() || *it != site) sites.insert(it, site);
    }
    for (std::uint32_t i : cell.recommended) recommended[cell.candidates[i].behaviour] = true;
}

std::vector<Finding> lint(const LintInput& in, const LintOptions& options) {
    std::vector<Finding> out;
    rules_never_fired(in, out);
    never_recommended(in, out);
    coverage_holes(in, options.distance, out);
    contradictory_cases(in, out);
    unqueried_values(in, out);
    near_breakpoints(in, options.margin, out);
    const auto& allows = in.program.allows;
    std::vector<bool> used(allows.size(), false);
    for (const Finding& f : out)
        if (const auto a = allow_of(in.program, f)) used[*a] = true;
    for (std::uint32_t a = 0; a < allows.size(); ++a)
        if (!allows[a].reason || allows[a].reason->empty()) out.emplace_back(AllowWithoutReason{a});
    for (std::uint32_t a = 0; a < allows.size(); ++a)
        if (!used[a]) out.emplace_back(StaleAllow{a});
    return out;
}

std::vector<Judgement> judge(const governor::Program& program, const std::vector<Finding>& findings, const LintOptions& options) {
    std::vector<Judgement> out;
    for (const Finding& f : findings) {
        Judgement j{Verdict::warning, allow_of(program, f)};
        const std::string_view code = code_of(f);
        if (listed(options.deny, code)) j.verdict = Verdict::denied;
        else if (j.allow || listed(options.allow, code)) j.verdict = Verdict::allowed;
        out.push_back(j);
    }
    return out;
}

LintRun lint_program(Explorer& explorer, const scenario::RunProgram& run, const governor::Program& program,
                     const kb::CaseBase* cases, const Box& space, const LintOptions& options) {
    LintRun out{{}, RecommendationLog(program.behaviours.size()), {}, {}, std::nullopt};
    for (std::uint32_t s = 0; s < run.scenarios.size(); ++s) {
        auto ex = explorer.explore(s, space, [&](std::uint32_t scenario, const scenario::DecisionRecord& at, const governor::Decision& cell) {
            out.log.record(scenario, at, cell);
        });
        if (!ex) {
            out.failed.emplace(s, ex.error());
            return out;
        }
        out.explorations.push_back(std::move(ex).value());
    }
    out.findings = lint({run, program, cases, out.explorations, out.log, space}, options);
    out.judgements = judge(program, out.findings, options);
    return out;
}

}  // namespace ethos::analysis
