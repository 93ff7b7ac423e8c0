// Lowering a governor: its values and thresholds, rules, risk, knowledge base, evaluator and
// explanations, from the checker's descriptor of it (check::GovernorInfo).
#include "engine/compiler/compiler_impl.hpp"

#include <filesystem>

#include "engine/builtins/registry.hpp"

namespace ethos::compiler::detail {

void Compiler::assemble(const check::GovernorInfo& gov) {
    for (const check::TraitInfo& t : cp_.traits) {
        std::vector<std::string> levels;
        if (t.enumeration)
            for (const check::EnumMember& m : cp_.enums[*t.enumeration].members) levels.push_back(m.label);
        out_.traits.push_back({t.name, t.lo, t.hi, t.integer, t.enumeration, std::move(levels), t.range});
    }
    for (const check::CharacterInfo& c : cp_.characters) {
        const check::Symbol& s = cp_.symbols[c.symbol];
        out_.characters.push_back({s.name, s.decl->doc, c.traits, s.decl->range});
    }
    for (const check::RuleInfo& r : cp_.rules) {
        const check::Symbol& s = cp_.symbols[r.symbol];
        RuleDesc rule;
        rule.id = r.id;
        rule.text = s.decl->doc;
        rule.range = s.decl->range;
        rule.require = r.require;
        rule.listed.assign(out_.behaviours.size(), false);
        for (std::uint32_t b : r.listed) rule.listed[behaviours_.at(b)] = true;
        if (r.when) rule.when = expr(*r.when);
        out_.rules.push_back(std::move(rule));
    }
    // Values, with their thresholds as functions of their traits.
    for (const check::ValueInfo& vi : gov.values) {
        ValueDesc v;
        v.name = cp_.symbols[vi.symbol].name;
        v.trait = vi.trait;
        if (vi.each_list) {   // a per-person value: its utility and `who` read the element
            v.persons = expr(*vi.each_list);
            v.person_slot = new_slot();
            scope_.emplace_back(vi.each, v.person_slot);
            v.utility = expr(*vi.utility);
            if (vi.who) v.who = expr(*vi.who);
            scope_.pop_back();
        } else {
            v.utility = expr(*vi.utility);
        }
        Node tn;
        tn.op = Op::trait;
        tn.a = v.trait;
        const NodeId trait_node = g().add(std::move(tn));
        v.positive = inline_call(gov.positive_threshold, {trait_node}, nullptr);
        v.negative = inline_call(gov.negative_threshold, {trait_node}, nullptr);
        out_.values.push_back(std::move(v));
    }
    if (gov.risk) out_.risk = expr(*gov.risk);
    if (gov.risk_threshold) out_.risk_threshold = expr(*gov.risk_threshold);
    for (std::uint32_t b : gov.prefer) out_.prefer.push_back(behaviours_.at(b));
    for (std::uint32_t d : gov.trace) out_.recorded.push_back({cp_.symbols[d].name, definition(d)});
    out_.allows = cp_.allows;
    if (gov.rules_only) {
        out_.rules_only = expr(*gov.rules_only);
        out_.rules_only_range = gov.rules_only->range;
    }
    if (gov.tie_break) {
        out_.recommended_slot = new_slot();
        scope_.emplace_back("recommended", out_.recommended_slot);
        const std::size_t first = g().nodes.size();
        out_.tie_break = expr(*gov.tie_break);
        scope_.pop_back();
        out_.tie_break_range = gov.tie_break->range;
        // Whether it draws at random (only the tie-break's own nodes can: E0510 elsewhere), and
        // its first draw, which a decision without a seed names.
        for (NodeId n = static_cast<NodeId>(first); n < g().nodes.size(); ++n)
            if (const Node& node = g().nodes[n]; node.op == Op::native && builtins::at(node.b).draws) {
                out_.tie_break_draw = n;
                break;
            }
    }
    out_.has_knowledge = gov.has_knowledge;
    if (gov.has_knowledge) knowledge(gov.knowledge);
    evaluator(gov.evaluator);
    explanations(gov.templates);
}

void Compiler::evaluator(const check::EvaluatorInfo& info) {
    EvaluatorDesc& e = out_.evaluator;
    e.name = cp_.symbols[info.function].name;
    e.shape = info.shape;
    // The assessed fields' expressions become nodes.
    for (const ast::Expr* x : info.assessed) e.assessed.push_back(x ? expr(*x) : constant(Value::none()));
    // A trait-threshold field's expression is a threshold: computed when it is first compared.
    std::vector<NodeId> trait_thresholds;
    for (const ast::Expr* x : info.trait_thresholds) trait_thresholds.push_back(x ? expr(*x) : constant(Value::none()));
    e.assessment_slot = new_slot();
    Node a;
    a.op = Op::local;
    a.slot = e.assessment_slot;
    e.verdict = inline_call(info.function, {g().add(std::move(a))}, nullptr);
    const auto threshold = [&](ThresholdDesc::Kind kind, std::uint32_t value, NodeId node) {
        e.thresholds.push_back({kind, value});
        out_.thresholds.push_back(node);
    };
    for (std::uint32_t i = 0; i < out_.values.size(); ++i) {
        threshold(ThresholdDesc::Kind::positive, i, out_.values[i].positive);
        threshold(ThresholdDesc::Kind::negative, i, out_.values[i].negative);
    }
    if (out_.risk_threshold != no_node) threshold(ThresholdDesc::Kind::risk, 0, out_.risk_threshold);
    e.first_trait_threshold = static_cast<std::uint32_t>(e.thresholds.size());
    for (std::uint32_t i = 0; i < trait_thresholds.size(); ++i) threshold(ThresholdDesc::Kind::assessed, i, trait_thresholds[i]);
}

void Compiler::knowledge(const check::KnowledgeInfo& info) {
    const check::Symbol& s = cp_.symbols[info.symbol];
    KnowledgeDesc& k = out_.knowledge;
    k.name = s.name;
    k.range = s.decl->range;
    const std::filesystem::path base = std::filesystem::path(sources_.file(s.decl->range.file).path()).parent_path();
    k.source = (base / info.source).lexically_normal().string();
    for (const ast::Property& p : s.decl->properties)
        if (p.key.text == "source" && p.value) k.source_range = p.value->range;
    k.schema = info.schema;
    for (const ast::Expr* q : info.queries) k.queries.push_back(expr(*q));
    if (info.k) k.k = expr(*info.k);
    if (info.weight) {
        k.distance_slot = new_slot();
        scope_.emplace_back("distance", k.distance_slot);
        k.weight = expr(*info.weight);
        scope_.pop_back();
    }
}

void Compiler::explanations(const std::vector<const ast::Expr*>& templates) {
    ExplanationDesc& x = out_.explanations;
    const std::pair<const char*, std::uint32_t*> locals[] = {
        {"action", &x.action_slot},       {"desirability", &x.desirability_slot}, {"rules", &x.rules_slot},
        {"intentions", &x.intentions_slot}, {"others", &x.others_slot},           {"cases", &x.cases_slot},
        {"distances", &x.distances_slot}, {"no_case", &x.no_case_slot}};
    for (const auto& [name, slot] : locals) {
        *slot = new_slot();
        scope_.emplace_back(name, *slot);
    }
    for (const ast::Expr* t : templates) x.templates.push_back(t ? expr(*t) : constant(Value::of_string("")));
    scope_.resize(scope_.size() - std::size(locals));
}

}  // namespace ethos::compiler::detail
