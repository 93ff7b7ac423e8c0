#include "engine/governor/governor.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/numerics/python_random.hpp"

namespace ethos::governor {

using graph::Kind;
using graph::Value;

Governor::Governor(Program program, const std::optional<std::string>& kb_path, kb::Method method,
                   const SourceSet* sources)
    : program_(std::move(program)), sources_(sources) {
    if (!program_.has_knowledge) {
        // No case base to load: every candidate has no expert opinion. A case file given for it
        // would be read by nothing, so it is an error, not ignored.
        if (kb_path) {
            kb_path_ = *kb_path;
            kb_error_ = fmt::format("governor `{}` has no knowledge base, so there is nothing to read from {}", program_.name, *kb_path);
        }
        return;
    }
    kb_path_ = kb_path.value_or(program_.knowledge.source);
    auto loaded = kb::load_case_base(kb_path_, program_.knowledge.schema);
    if (loaded) {
        case_base_ = std::make_unique<kb::CaseBase>(std::move(loaded).value());
        retriever_ = std::make_unique<kb::Retriever>(*case_base_, method);
        retriever_->prepare();
    } else {
        kb_error_ = loaded.error().message;
    }
}

Governor::~Governor() = default;

std::string desirability_text(double desirability, const Program& program) {
    if (program.evaluator.shape.desirability_number) return graph::python_repr(desirability);
    return fmt::format("{}", static_cast<std::int64_t>(desirability));
}

Workspace::Workspace(const Governor& governor) : gov_(&governor), eval_(std::make_unique<graph::Evaluator>(governor.program_)) {}
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

void Workspace::set_coverage(CoverageSink* sink) {
    coverage_ = sink;
    eval_->set_branch_sink(sink);
}

RuntimeFault Governor::fault_at(graph::NodeId node, std::string message) const {
    if (!message.empty() && message.back() == '.') message.pop_back();  // "(at …)" ends the sentence
    RuntimeFault out{std::move(message), {}, false, {}};
    if (node != graph::no_node && program_.graph.nodes[node].located) {
        out.where = program_.graph.nodes[node].range;
        out.located = true;
        if (sources_) out.at = sources_->position(out.where);
    }
    return out;
}

std::optional<RuntimeFault> Workspace::take_fault(std::string_view what, std::string_view name) {
    if (!eval_->fault()) return std::nullopt;
    const std::string context = name.empty() ? std::string(what) : fmt::format("{} `{}`", what, name);
    RuntimeFault out = gov_->fault_at(eval_->fault()->node, fmt::format("{}: {}", context, eval_->fault()->message));
    eval_->clear_fault();
    return out;
}

std::string Governor::mode_at() const {
    return sources_ ? fmt::format(" (at {})", sources_->position(program_.rules_only_range)) : std::string();
}

std::string Governor::tie_break_at() const {
    return sources_ ? sources_->position(program_.tie_break_range) : std::string();
}

std::string Governor::no_case_text(const kb::Opinion& op) const {
    if (op.opinion != -1 || op.no_case.empty()) return "";
    if (!program_.has_knowledge) return fmt::format("governor `{}` has no knowledge base", program_.name);
    const governor::KnowledgeDesc& k = program_.knowledge;
    const std::string decl = sources_ ? fmt::format(" at {}", sources_->position(k.range)) : "";
    return fmt::format("in {}, {}; knowledge `{}`{}", kb_path_, op.no_case, k.name, decl);
}

namespace {

// How a string, an enum member (by its label) or a behaviour (by its name) names itself: what a
// case base compares, and who an element of a per-person value's list is.
std::string_view name_of(const Value& v, const Program& p) {
    switch (v.kind) {
        case Kind::enumeration: return p.enums[v.ref].labels[v.member];
        case Kind::behaviour: return p.behaviours[v.ref];
        default: return v.text;
    }
}

// What the knowledge base compares: enum members by label, behaviours by name, numbers as numbers.
// Written into `out` in place, so that its text keeps its capacity from one candidate to the next.
void to_query(kb::Value& out, const Value& v, const Program& p) {
    auto text = [&](std::string_view t) {
        out.tag = kb::Value::Tag::text;
        out.text.assign(t);
        out.number = 0.0;
    };
    auto number = [&](double x) {
        out.tag = kb::Value::Tag::number;
        out.text.clear();
        out.number = x;
    };
    switch (v.kind) {
        case Kind::boolean: text(v.boolean ? "true" : "false"); return;
        case Kind::integer: number(static_cast<double>(v.integer)); return;
        case Kind::number: number(v.number); return;
        case Kind::string:
        case Kind::enumeration:
        case Kind::behaviour: text(name_of(v, p)); return;
        case Kind::list: {   // a set-valued feature's query: its elements' texts, as a set
            // Written over the strings the last candidate left, so that a set of the same size
            // allocates nothing from one candidate to the next.
            kb::Value one;
            std::size_t n = 0;
            if (v.items)
                for (const Value& x : *v.items) {
                    to_query(one, x, p);
                    if (one.tag != kb::Value::Tag::text) continue;
                    if (n == out.items.size()) out.items.emplace_back();
                    out.items[n++].assign(one.text);
                }
            std::sort(out.items.begin(), out.items.begin() + static_cast<std::ptrdiff_t>(n));
            n = static_cast<std::size_t>(std::unique(out.items.begin(), out.items.begin() + static_cast<std::ptrdiff_t>(n)) - out.items.begin());
            out.items.resize(n);
            out.tag = kb::Value::Tag::set;
            out.text.clear();
            out.number = 0.0;
            return;
        }
        default:
            out.tag = kb::Value::Tag::missing;
            out.text.clear();
            out.number = 0.0;
            return;
    }
}

// A report made ready for another candidate: as CandidateReport{}, but every list keeps its
// capacity, so that rating a candidate allocates nothing for its report in steady state. The
// opinion is left to the knowledge base, which overwrites all of it in place (or to
// no_opinion, when the candidate never reaches it).
void reset(CandidateReport& r) {
    r.rules_broken.clear();
    r.utilities.clear();
    r.utility_faulted.clear();
    r.utility_absent.clear();
    r.persons.clear();
    r.risk = 0;
    r.risk_faulted = false;
    r.branch = r.branch_label = r.outcome = rules_only;
    r.outcome_index = 0;
    r.checks.clear();
    r.tests.clear();
    r.others.clear();
    r.risk_threshold.reset();
    r.risk_checked = false;
    r.desirability = 0;
    r.verdict.clear();
    r.explanation.clear();
    r.fault.reset();
    r.by_mode = false;
    r.trait_tests.clear();
}


// The opinion of a candidate that made no query: as kb::Opinion{}.
void no_opinion(kb::Opinion& op) {
    op.opinion = -1;
    op.intention.clear();
    op.neighbours.clear();
    op.votes[0] = op.votes[1] = 0.0;
    op.subset_size = 0;
    op.encoded_query.clear();
    op.no_case.clear();
    op.partition_size = 0;
    op.unfamiliar.clear();
}

}  // namespace

// A list of the evaluator's (graph::ListPool): `each` appends to it.
template <class Each>
Value Workspace::list(Each each, Kind kind, std::uint32_t ref) {
    graph::ListPool::Items items = eval_->new_items();
    each(*items);
    return Value::of_items(std::move(items), kind, ref);
}

Value Workspace::integers(const std::vector<std::int64_t>& xs) {
    return list([&](std::vector<Value>& out) {
        for (auto x : xs) out.push_back(Value::of_int(x));
    });
}

Value Workspace::strings(const std::vector<std::string>& xs) {
    return list([&](std::vector<Value>& out) {
        for (const auto& x : xs) out.push_back(Value::of_string(x));
    });
}

void Workspace::check_rules(CandidateReport& r, std::uint32_t behaviour, std::optional<RuntimeFault>& fault) {
    const std::size_t broken_before = r.rules_broken.size();
    for (const governor::RuleDesc& rule : gov_->program_.rules) {
        bool when = true;
        if (rule.when != graph::no_node) {
            const Value v = eval_->eval(rule.when);
            if (eval_->fault()) {
                auto f = take_fault(fmt::format("the condition of rule {}", rule.id));
                // A rule that cannot be evaluated is treated as broken: the safe side.
                if (!fault) fault = f;
                r.rules_broken.push_back(rule.id);
                continue;
            }
            when = v.boolean;
        }
        const bool listed = rule.listed[behaviour];
        if (when && (rule.require ? !listed : listed)) r.rules_broken.push_back(rule.id);
    }
    if (coverage_)   // rules are in ascending id, and so is what was broken
        for (std::size_t i = 0, k = broken_before; i < gov_->program_.rules.size() && k < r.rules_broken.size(); ++i)
            if (gov_->program_.rules[i].id == r.rules_broken[k]) {
                coverage_->rule_fired(i);
                ++k;
            }
}

void Workspace::consult(CandidateReport& r, std::optional<RuntimeFault>& fault) {
    const Program& program = gov_->program_;
    if (!program.has_knowledge) {   // no expert opinion, and nothing failed
        no_opinion(r.kb);
        r.kb.no_case = "the governor has no knowledge base";
        return;
    }
    if (!fault && !gov_->retriever_) fault = RuntimeFault{fmt::format("the knowledge base is not available: {}", *gov_->kb_error_), {}, false, {}};
    if (fault) no_opinion(r.kb);
    const auto& k = program.knowledge;
    std::optional<std::size_t> neighbours;   // this candidate's `k`, when the policy computes it
    if (!fault && k.k != graph::no_node) {
        const Value n = eval_->eval(k.k);
        if (auto f = take_fault("the knowledge base's `k`")) {
            fault = f;
        } else if (n.integer < 1 || n.integer > 1000) {
            fault = gov_->fault_at(k.k, fmt::format("the knowledge base's `k` is {}; it must be from 1 to 1000", n.integer));
        } else {
            neighbours = static_cast<std::size_t>(n.integer);
        }
        if (fault) no_opinion(r.kb);
    }
    if (!fault) {
        std::optional<RuntimeFault> bad_weight;  // a vote must not be negative, NaN or infinite
        auto weight = [&](double d) {
            eval_->set_local(k.distance_slot, Value::of_number(d));
            const Value w = eval_->eval(k.weight);
            if (eval_->fault()) return 0.0;
            const double x = w.as_double();
            if (!bad_weight && !(std::isfinite(x) && x >= 0.0))
                bad_weight = gov_->fault_at(k.weight, fmt::format("the weight of a case at distance {} is {}; a weight must be a finite number of at least 0",
                                                            graph::python_repr(d), graph::python_repr(x)));
            return x;
        };
        gov_->retriever_->consult(r.query, std::cref(weight), r.kb, kb_scratch_, neighbours);   // cref: no std::function allocation
        if (auto f = take_fault("the weight of a neighbour")) fault = f;
        if (!fault && bad_weight) fault = bad_weight;
        if (coverage_)
            for (const kb::Neighbour& n : r.kb.neighbours) coverage_->case_retrieved(n.index);
    }
}

void Workspace::rate(CandidateReport& r, std::uint32_t behaviour, double risk_threshold,
                     const std::optional<RuntimeFault>& decision_fault, bool mode_holds) {
    const Program& program = gov_->program_;
    reset(r);
    r.behaviour = behaviour;
    eval_->begin_candidate(behaviour);
    // Rules first: they decide even when everything else fails.
    std::optional<RuntimeFault> fault = decision_fault;
    check_rules(r, behaviour, fault);
    const bool broken = !r.rules_broken.empty();
    auto number = [&](graph::NodeId node, const char* what, std::string_view name, bool& faulted) {
        const Value v = eval_->eval(node);
        faulted = false;
        if (auto f = take_fault(what, name)) {
            if (!fault) fault = f;
            faulted = true;
            return 0.0;
        }
        return v.as_double();
    };
    for (std::uint32_t vi = 0; vi < program.values.size(); ++vi) {
        const governor::ValueDesc& v = program.values[vi];
        if (v.per_person()) {
            // One utility per element of the list, in its order; the value itself has none.
            r.utility_faulted.push_back(!rate_persons(r, vi, fault));
            r.utilities.push_back(0.0);
            r.utility_absent.push_back(true);
            continue;
        }
        // An optional value's `none`: its stakeholder is absent for this candidate.
        const Value u = eval_->eval(v.utility);
        bool faulted = false;
        if (auto f = take_fault("the utility of", v.name)) {
            if (!fault) fault = f;
            faulted = true;
        }
        const bool absent = !faulted && u.kind == Kind::none;
        r.utilities.push_back(faulted || absent ? 0.0 : u.as_double());
        r.utility_faulted.push_back(faulted);
        r.utility_absent.push_back(absent);
    }
    r.risk_faulted = false;
    if (program.risk != graph::no_node) r.risk = number(program.risk, "the risk", {}, r.risk_faulted);
    r.recorded.resize(program.recorded.size());
    for (std::size_t i = 0; i < program.recorded.size(); ++i) {
        const governor::RecordedDesc& rec = program.recorded[i];
        Value v = eval_->eval(rec.node);
        if (auto f = take_fault("the traced value", rec.name)) {
            if (!fault) fault = f;
        }
        r.recorded[i].first.assign(rec.name);
        r.recorded[i].second = std::move(v);
    }
    const governor::EvaluatorDesc& ev = program.evaluator;
    // In the mode `rules_only` the evaluator is not called, so its assessment is not made.
    const std::size_t assessed = mode_holds ? 0 : ev.assessed.size();
    r.assessed.resize(assessed);
    for (std::size_t i = 0; i < assessed; ++i) {
        Value v = eval_->eval(ev.assessed[i]);
        if (auto f = take_fault("the assessed field", ev.shape.assessed[i])) {
            if (!fault) fault = f;
        }
        r.assessed[i].first.assign(ev.shape.assessed[i]);
        r.assessed[i].second = std::move(v);
    }
    // In the mode `rules_only`, the knowledge base is not queried at all: no query, no neighbours,
    // no flags of unfamiliar ground.
    const std::size_t queried = mode_holds ? 0 : program.knowledge.queries.size();
    r.query.resize(queried);
    for (std::size_t i = 0; i < queried; ++i) {
        const Value v = eval_->eval(program.knowledge.queries[i]);
        if (auto f = take_fault("the query's feature", program.knowledge.schema.features[i].name)) {
            if (!fault) fault = f;
        }
        to_query(r.query[i], v, program);
    }
    if (mode_holds) {
        no_opinion(r.kb);
        r.kb.no_case = "the knowledge base was not consulted: the governor's mode `rules_only` holds";
    } else {
        consult(r, fault);
    }
    // The evaluator refuses non-finite arithmetic; this also catches a non-finite constant or input.
    for (std::size_t i = 0; i < r.utilities.size() && !fault; ++i)
        if (!r.utility_absent[i] && !std::isfinite(r.utilities[i]))
            fault = gov_->fault_at(program.values[i].utility, fmt::format("the utility of `{}` is {}", program.values[i].name,
                                                                     graph::python_repr(r.utilities[i])));
    for (const PersonUtility& pu : r.persons)
        if (!fault && !pu.absent && !std::isfinite(pu.utility))
            fault = gov_->fault_at(program.values[pu.value].utility, fmt::format("the utility of `{}` for `{}` is {}", program.values[pu.value].name,
                                                                                pu.who, graph::python_repr(pu.utility)));
    if (!fault && !std::isfinite(r.risk))
        fault = gov_->fault_at(program.risk, fmt::format("the risk is {}", graph::python_repr(r.risk)));
    if (fault) {
        r.fault = fault;
        r.desirability = broken ? 0 : 1;
        return;
    }
    if (mode_holds) {   // the mode: the rules alone decide, as they do when a fault leaves nothing else
        r.by_mode = true;
        r.desirability = broken ? 0 : 1;
        return;
    }
    fault = evaluate(r, risk_threshold);
    if (fault) {  // the evaluator failed
        r.fault = fault;
        r.branch = r.branch_label = r.outcome = rules_only;
        r.checks.clear();
        r.trait_tests.clear();
        r.others.clear();
        r.verdict.clear();
        r.risk_threshold.reset();
        r.risk_checked = false;
        r.desirability = broken ? 0 : 1;
    }
}

bool Workspace::rate_persons(CandidateReport& r, std::uint32_t value, std::optional<RuntimeFault>& fault) {
    const Program& program = gov_->program_;
    const governor::ValueDesc& v = program.values[value];
    const Value people = eval_->eval(v.persons);
    if (auto f = take_fault("the list of", v.name)) {
        if (!fault) fault = f;
        return false;
    }
    const std::size_t first = r.persons.size();
    const std::size_t n = people.items ? people.items->size() : 0;
    for (std::size_t k = 0; k < n; ++k) {
        eval_->set_local(v.person_slot, (*people.items)[k]);   // rebinding a local: read each result at once
        PersonUtility pu;
        pu.value = value;
        if (v.who != graph::no_node) {
            const Value w = eval_->eval(v.who);
            if (auto f = take_fault("the `who` of", v.name)) {
                if (!fault) fault = f;
                r.persons.resize(first);
                return false;
            }
            pu.who = w.text;
        } else {
            pu.who = name_of((*people.items)[k], program);
        }
        const Value u = eval_->eval(v.utility);
        if (eval_->fault()) {   // named with the person (formatted only then: no allocation per person)
            auto f = take_fault(fmt::format("the utility of `{}` for", v.name), pu.who);
            if (!fault) fault = f;
            r.persons.resize(first);
            return false;
        }
        pu.absent = u.kind == Kind::none;
        pu.utility = pu.absent ? 0.0 : u.as_double();
        r.persons.push_back(std::move(pu));
    }
    return true;
}

std::span<const PersonUtility> persons_of(const CandidateReport& r, std::uint32_t value) {
    std::size_t b = 0;
    while (b < r.persons.size() && r.persons[b].value != value) ++b;
    std::size_t e = b;
    while (e < r.persons.size() && r.persons[e].value == value) ++e;
    return std::span<const PersonUtility>(r.persons).subspan(b, e - b);
}

Value Workspace::assessment(const CandidateReport& r) {
    const Program& program = gov_->program_;
    const governor::EvaluatorDesc& ev = program.evaluator;
    const shape::EvaluatorShape& shape = ev.shape;
    auto valuation = [&](std::uint32_t i) {
        return list([&](std::vector<Value>& v) {
            for (shape::ValuationField vf : shape.valuation) {
                switch (vf) {
                    case shape::ValuationField::name: v.push_back(Value::of_string(program.values[i].name)); break;
                    case shape::ValuationField::utility:   // `none` for an absent value (the record says `number?`)
                        v.push_back(r.utility_absent[i] ? Value::none() : Value::of_number(r.utilities[i]));
                        break;
                    case shape::ValuationField::positive: v.push_back(Value::of_threshold(2 * i)); break;
                    case shape::ValuationField::negative: v.push_back(Value::of_threshold(2 * i + 1)); break;
                    case shape::ValuationField::each:   // one record per element of a per-person value's list
                        v.push_back(list([&](std::vector<Value>& ps) {
                            for (const PersonUtility& pu : persons_of(r, i))
                                ps.push_back(list([&](std::vector<Value>& f) {
                                    for (shape::PersonField pf : shape.person)
                                        f.push_back(pf == shape::PersonField::who ? Value::of_string(pu.who)
                                                    : pu.absent                   ? Value::none()
                                                                                  : Value::of_number(pu.utility));
                                }, Kind::record, *shape.person_record));
                        }));
                        break;
                }
            }
        }, Kind::record, *shape.valuation_record);
    };
    // The nearest cases, in the order the retrieval gave them (nearest first, exact ties in the
    // case base's order); none without a knowledge base or when it was not consulted.
    auto neighbour = [&](const kb::Neighbour& n) {
        return list([&](std::vector<Value>& v) {
            for (shape::NeighbourField nf : shape.neighbour) {
                switch (nf) {
                    case shape::NeighbourField::id: v.push_back(Value::of_int(n.case_id)); break;
                    case shape::NeighbourField::label: v.push_back(Value::of_int(n.label)); break;
                    case shape::NeighbourField::intention:
                        v.push_back(strings(n.intention.empty() ? std::vector<std::string>{} : std::vector<std::string>{n.intention}));
                        break;
                    case shape::NeighbourField::distance: v.push_back(Value::of_number(n.distance)); break;
                    case shape::NeighbourField::weight: v.push_back(Value::of_number(n.weight)); break;
                }
            }
        }, Kind::record, *shape.neighbour_record);
    };
    return list([&](std::vector<Value>& fields) {
        std::size_t assessed = 0;
        std::uint32_t trait_threshold = ev.first_trait_threshold;
        for (shape::AssessmentField f : shape.assessment) {
            switch (f) {
                case shape::AssessmentField::rules: fields.push_back(integers(r.rules_broken)); break;
                case shape::AssessmentField::opinion: fields.push_back(Value::of_int(r.kb.opinion)); break;
                case shape::AssessmentField::intention: fields.push_back(strings(r.kb.intention)); break;
                case shape::AssessmentField::values:
                    fields.push_back(list([&](std::vector<Value>& values) {
                        for (std::uint32_t i = 0; i < program.values.size(); ++i) values.push_back(valuation(i));
                    }));
                    break;
                case shape::AssessmentField::risk: fields.push_back(Value::of_number(r.risk)); break;
                case shape::AssessmentField::risk_threshold:   // after the values' two each
                    fields.push_back(Value::of_threshold(static_cast<std::uint32_t>(2 * program.values.size())));
                    break;
                case shape::AssessmentField::assessed: fields.push_back(r.assessed[assessed++].second); break;
                case shape::AssessmentField::trait_threshold: fields.push_back(Value::of_threshold(trait_threshold++)); break;
                case shape::AssessmentField::neighbours:
                    fields.push_back(list([&](std::vector<Value>& ns) {
                        for (const kb::Neighbour& n : r.kb.neighbours) ns.push_back(neighbour(n));
                    }));
                    break;
            }
        }
    }, Kind::record, shape.assessment_record);
}

std::optional<RuntimeFault> Workspace::evaluate(CandidateReport& r, double risk_threshold) {
    const Program& program = gov_->program_;
    const governor::EvaluatorDesc& ev = program.evaluator;
    const shape::EvaluatorShape& shape = ev.shape;
    eval_->set_local(ev.assessment_slot, assessment(r));
    const Value verdict = eval_->eval(ev.verdict);
    if (const auto& f = eval_->fault()) {
        if (f->threshold) {
            const governor::ThresholdDesc& t = ev.thresholds[*f->threshold];
            if (t.kind == governor::ThresholdDesc::Kind::risk) return take_fault("the risk threshold");
            if (t.kind == governor::ThresholdDesc::Kind::assessed) return take_fault("the threshold", shape.trait_thresholds[t.value]);
            return take_fault("the threshold of", program.values[t.value].name);
        }
        return take_fault("the evaluator", ev.name);
    }
    const std::vector<Value>& v = *verdict.items;
    const Value& outcome = v[shape.outcome_field];
    r.outcome_index = outcome.member;
    r.outcome = program.enums[outcome.ref].members[outcome.member];
    const Value& branch = shape.branch_field ? v[*shape.branch_field] : outcome;
    r.branch = program.enums[branch.ref].members[branch.member];
    r.branch_label = program.enums[branch.ref].labels[branch.member];
    const Value& desirability = v[shape.desirability_field];
    if (!shape.desirability_number && desirability.integer != 0 && desirability.integer != 1)
        return gov_->fault_at(ev.verdict, fmt::format("the evaluator `{}` gave a desirability of {}; a desirability is 0 or 1",
                                                       ev.name, desirability.integer));
    // A number may grade desirability, but only finitely: the recommended are compared exactly.
    if (shape.desirability_number && !std::isfinite(desirability.number))
        return gov_->fault_at(ev.verdict, fmt::format("the evaluator `{}` gave a desirability of {}; a desirability is finite",
                                                       ev.name, graph::python_repr(desirability.number)));
    r.desirability = desirability.as_double();
    const std::vector<std::string>& fields = program.records[verdict.ref].fields;
    r.verdict.resize(shape.verdict_fields.size());
    for (std::size_t i = 0; i < shape.verdict_fields.size(); ++i) {
        r.verdict[i].first.assign(fields[shape.verdict_fields[i]]);
        r.verdict[i].second = v[shape.verdict_fields[i]];
    }
    if (shape.others_field)
        for (const Value& o : *v[*shape.others_field].items) r.others.push_back(o.text);
    // What the evaluator compared, as the reports show it: the value checks, then the risk's.
    r.tests = eval_->threshold_tests();
    for (const graph::ThresholdTest& t : r.tests) {
        const governor::ThresholdDesc& d = ev.thresholds[t.threshold];
        if (t.other || d.kind == governor::ThresholdDesc::Kind::assessed) {   // a trait-threshold field's, or trait against trait
            TraitTest x;
            const std::string name = ev.threshold_name(t.threshold, program.values);
            const std::string other = t.other ? ev.threshold_name(*t.other, program.values) : std::string();
            x.left = t.threshold_left ? name : other;
            x.right = t.threshold_left ? other : name;
            x.left_value = t.threshold_left ? t.value : t.quantity;
            x.right_value = t.threshold_left ? t.quantity : t.value;
            x.op = t.op == graph::Op::lt ? "<" : t.op == graph::Op::le ? "<=" : t.op == graph::Op::gt ? ">" : ">=";
            x.holds = t.result;
            r.trait_tests.push_back(std::move(x));
            continue;
        }
        if (d.kind == governor::ThresholdDesc::Kind::risk) {
            r.risk_checked = true;
            continue;
        }
        r.checks.push_back({program.values[d.value].name, t.quantity, d.kind == governor::ThresholdDesc::Kind::positive, t.value, t.result});
    }
    // The risk threshold is reported with the tests, when the evaluator is given it.
    const auto& given = shape.assessment;
    if (!r.tests.empty() && std::find(given.begin(), given.end(), shape::AssessmentField::risk_threshold) != given.end())
        r.risk_threshold = risk_threshold;
    return std::nullopt;
}

void Workspace::explain(CandidateReport& r) {
    const Program& program = gov_->program_;
    const std::string& action = program.behaviours[r.behaviour];
    if (r.fault) {
        r.explanation = fmt::format("Action {} desirability: {} from the rules alone{}. The evaluator `{}` was not applied: {}.", action,
                                    desirability_text(r.desirability, program),
                                    r.rules_broken.empty() ? " (no rule broken)" : fmt::format(" (rules {} broken)", fmt::join(r.rules_broken, ", ")),
                                    program.evaluator.name, r.fault->text());
        return;
    }
    if (r.by_mode) {
        r.explanation = fmt::format("Action {} desirability: {} from the rules alone{}: the governor's mode `rules_only` holds{}, so neither "
                                    "the knowledge base nor the evaluator `{}` was consulted.",
                                    action, desirability_text(r.desirability, program),
                                    r.rules_broken.empty() ? " (no rule broken)" : fmt::format(" (rules {} broken)", fmt::join(r.rules_broken, ", ")),
                                    gov_->mode_at(), program.evaluator.name);
        return;
    }
    const governor::ExplanationDesc& x = program.explanations;
    eval_->set_local(x.action_slot, Value::of_string(action));
    eval_->set_local(x.desirability_slot, program.evaluator.shape.desirability_number
                                              ? Value::of_number(r.desirability)
                                              : Value::of_int(static_cast<std::int64_t>(r.desirability)));
    eval_->set_local(x.rules_slot, integers(r.rules_broken));
    eval_->set_local(x.intentions_slot, strings(r.kb.intention));
    eval_->set_local(x.others_slot, strings(r.others));
    eval_->set_local(x.cases_slot, list([&](std::vector<Value>& out) {
        for (const auto& n : r.kb.neighbours) out.push_back(Value::of_int(n.case_id));
    }));
    eval_->set_local(x.distances_slot, list([&](std::vector<Value>& out) {
        for (const auto& n : r.kb.neighbours) out.push_back(Value::of_number(n.distance));
    }));
    eval_->set_local(x.no_case_slot, Value::of_string(gov_->no_case_text(r.kb)));
    const Value text = eval_->eval(x.templates[r.outcome_index]);
    if (auto f = take_fault("the template", r.outcome)) {
        r.explanation = fmt::format("Action {} desirability: {}. (The explanation could not be rendered: {}.)", action,
                                    desirability_text(r.desirability, program), f->text());
        return;
    }
    r.explanation = text.text;
}

std::uint32_t Workspace::stated_tie_break(Decision& d) {
    const Program& program = gov_->program_;
    eval_->set_local(program.recommended_slot, list([&](std::vector<Value>& out) {
        for (std::uint32_t i : d.recommended) out.push_back(Value::of_behaviour(d.candidates[i].behaviour));
    }));
    // A tie-break that draws does so from a generator of its own, seeded with the decision's seed,
    // never from the world's: adding one changes no draw of the world's.
    std::optional<num::PythonRandom> random;
    if (program.tie_break_draw != graph::no_node) {
        if (!tie_seed_) {
            d.tie_break_fault = gov_->fault_at(program.tie_break_draw,
                                               "the governor's tie-break `tie_break` draws at random, but this decision has no seed: give "
                                               "`ethos decide --seed <int>`, a `\"seed\"` in the request, or the run a seed");
            return d.recommended[0];
        }
        random.emplace(*tie_seed_);
    }
    eval_->attach_random(random ? &*random : nullptr);
    const Value chosen = eval_->eval(program.tie_break);
    eval_->attach_random(nullptr);
    if (auto f = take_fault("the governor's tie-break `tie_break`")) {
        d.tie_break_fault = std::move(f);
        return d.recommended[0];
    }
    if (chosen.kind == Kind::behaviour)
        for (std::uint32_t i : d.recommended)
            if (d.candidates[i].behaviour == chosen.ref) return i;
    std::vector<std::string> names;
    for (std::uint32_t i : d.recommended) names.push_back(program.behaviours[d.candidates[i].behaviour]);
    d.tie_break_fault = gov_->fault_at(
        program.tie_break, chosen.kind == Kind::behaviour
                               ? fmt::format("the governor's tie-break `tie_break` gave `{}`, which is not recommended (the recommended are {})",
                                             program.behaviours[chosen.ref], fmt::join(names, ", "))
                               : fmt::format("the governor's tie-break `tie_break` gave none (the recommended are {})", fmt::join(names, ", ")));
    return d.recommended[0];
}

std::uint64_t Workspace::operations() const { return eval_->decision_spent(); }

const std::string& Workspace::explain(std::size_t i) {
    CandidateReport& r = decision_.candidates.at(i);
    if (!explained_[i]) {
        // The decision's caches still hold this decision's inputs; the candidate's are rebuilt.
        if (!r.fault) eval_->begin_explanation(r.behaviour);
        explain(r);
        explained_[i] = true;
    }
    return r.explanation;
}

const Decision& Workspace::decide(const std::vector<Value>& blackboard, const std::vector<std::uint32_t>& candidates,
                                  const std::vector<double>& traits, Explain explain_when) {
    const Program& program = gov_->program_;
    Decision& d = decision_;
    if (&blackboard != &blackboard_) blackboard_ = blackboard;
    if (&traits != &traits_) traits_ = traits;
    // Reports beyond this decision's candidates are set aside, not destroyed, so that their
    // capacity serves a later decision with more candidates.
    while (d.candidates.size() > candidates.size()) {
        spare_.push_back(std::move(d.candidates.back()));
        d.candidates.pop_back();
    }
    while (d.candidates.size() < candidates.size()) {
        if (spare_.empty()) {
            d.candidates.emplace_back();
            continue;
        }
        d.candidates.push_back(std::move(spare_.back()));
        spare_.pop_back();
    }
    d.recommended.clear();
    d.tie_break_at.clear();
    d.tie_break_fault.reset();
    explained_.assign(candidates.size(), false);
    eval_->begin_decision(blackboard_, traits_);
    const Value threshold = program.risk_threshold != graph::no_node ? eval_->eval(program.risk_threshold) : Value::of_number(0.0);
    std::optional<RuntimeFault> decision_fault = take_fault("the risk threshold");
    // The mode, once per decision. One that cannot be evaluated leaves every candidate to the rules
    // alone with the fault said, the safe side, as a failing risk threshold does.
    bool mode_holds = false;
    d.rules_only.reset();
    d.mode.clear();
    if (program.rules_only != graph::no_node) {
        const Value held = eval_->eval(program.rules_only);
        if (auto f = take_fault("the governor's mode `rules_only`")) {
            if (!decision_fault) decision_fault = f;
        } else {
            mode_holds = held.boolean;
            d.rules_only = mode_holds;
            d.mode = mode_holds ? fmt::format("the rules alone decide: `rules_only` holds{}", gov_->mode_at())
                                : fmt::format("the evaluator `{}` decides: `rules_only` does not hold{}", program.evaluator.name, gov_->mode_at());
        }
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        rate(d.candidates[i], candidates[i], threshold.as_double(), decision_fault, mode_holds);
        if (explain_when == Explain::all) {
            explain(d.candidates[i]);
            explained_[i] = true;
        }
    }
    // The most desirable, compared exactly (every desirability is finite: a fault gives 0 or 1).
    double best = d.candidates.empty() ? 0.0 : d.candidates[0].desirability;
    for (const CandidateReport& c : d.candidates) best = std::max(best, c.desirability);
    for (std::uint32_t i = 0; i < d.candidates.size(); ++i)
        if (d.candidates[i].desirability == best) d.recommended.push_back(i);
    if (d.recommended.size() == 1) {
        d.executed = d.recommended[0];
        d.tie_break = "single";
        return d;
    }
    if (program.tie_break != graph::no_node) {
        d.executed = stated_tie_break(d);
        d.tie_break = "stated";
        d.tie_break_at = gov_->tie_break_at();
        return d;
    }
    for (std::uint32_t i : d.recommended) {
        const auto& prefer = program.prefer;
        if (std::find(prefer.begin(), prefer.end(), d.candidates[i].behaviour) != prefer.end()) {
            d.executed = i;
            d.tie_break = "preferred";
            return d;
        }
    }
    d.executed = d.recommended.empty() ? 0 : d.recommended[0];
    d.tie_break = "first_recommended";
    return d;
}

}  // namespace ethos::governor
