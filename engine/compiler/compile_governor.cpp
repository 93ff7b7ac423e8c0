// Lowering a governor: its values and thresholds, rules, risk, knowledge base, evaluator and
// explanations, from the checked declarations.
#include "engine/compiler/compiler_impl.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::compiler::detail {

const ast::Property* Compiler::property(const ast::Decl& d, const char* key) const {
    for (const ast::Property& p : d.properties)
        if (p.key.text == key) return &p;
    return nullptr;
}

std::optional<std::uint32_t> Compiler::find_symbol(SymbolKind kind, const std::string& name) const {
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
        if (cp_.symbols[i].kind == kind && cp_.symbols[i].name == name) return i;
    return std::nullopt;
}

double Compiler::constant_number(const ast::Expr& e) {
    auto saved = std::move(scope_);
    scope_.clear();
    const NodeId n = expr(e);
    scope_ = std::move(saved);
    if (!is_constant(n) || !g().nodes[n].constant.is_numeric()) {
        fail("internal: a constant number was expected");
        return 0;
    }
    return g().nodes[n].constant.as_double();
}

std::string Compiler::string_property(const ast::Decl& d, const char* key, std::string fallback) {
    const ast::Property* p = property(d, key);
    if (!p) return fallback;
    const NodeId n = expr(*p->value);
    return is_constant(n) ? g().nodes[n].constant.text : fallback;
}

void Compiler::assemble(const check::Symbol& governor) {
    const ast::Decl& gd = *governor.decl;
    // Traits and characters.
    for (const check::Symbol& s : cp_.symbols) {
        if (s.kind != SymbolKind::traits) continue;
        for (const ast::Field& f : s.decl->fields)
            out_.traits.push_back({f.name.text, f.type->lo ? constant_number(*f.type->lo) : 0.0,
                                   f.type->hi ? constant_number(*f.type->hi) : 0.0, f.type->kind == ast::TypeKind::integer});
    }
    for (const check::Symbol& s : cp_.symbols) {
        if (s.kind != SymbolKind::character) continue;
        CharacterDesc c{s.name, s.decl->doc, std::vector<double>(out_.traits.size(), 0.0), s.decl->range};
        for (const ast::Property& p : s.decl->properties)
            for (std::size_t t = 0; t < out_.traits.size(); ++t)
                if (out_.traits[t].name == p.key.text) c.traits[t] = constant_number(*p.value);
        out_.characters.push_back(std::move(c));
    }
    // Rules, ascending by id.
    std::vector<std::uint32_t> rules;
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
        if (cp_.symbols[i].kind == SymbolKind::rule) rules.push_back(i);
    std::sort(rules.begin(), rules.end(),
              [&](std::uint32_t a, std::uint32_t b) { return cp_.symbols[a].decl->rule_id < cp_.symbols[b].decl->rule_id; });
    for (std::uint32_t r : rules) {
        const ast::Decl& d = *cp_.symbols[r].decl;
        RuleDesc rule;
        rule.id = d.rule_id;
        rule.text = d.doc;
        rule.range = d.range;
        rule.require = d.rule_mode == ast::RuleMode::require;
        rule.listed.assign(out_.behaviours.size(), false);
        for (const ast::Name& n : d.names)
            if (auto b = out_.behaviour(n.text)) rule.listed[*b] = true;
        if (d.value) rule.when = expr(*d.value);
        out_.rules.push_back(std::move(rule));
    }
    // Values, with their thresholds as functions of their traits.
    const ast::Property* values = property(gd, "values");
    const std::uint32_t pos_fn = symbol_named(*property(gd, "positive_threshold")->value);
    const std::uint32_t neg_fn = symbol_named(*property(gd, "negative_threshold")->value);
    for (const auto& item : values->value->operands) {
        const ast::Decl& vd = *cp_.symbols[symbol_named(*item)].decl;
        ValueDesc v;
        v.name = vd.name.text;
        const std::string trait = property(vd, "trait")->value->name.text;
        for (std::uint32_t t = 0; t < out_.traits.size(); ++t)
            if (out_.traits[t].name == trait) v.trait = t;
        v.utility = expr(*property(vd, "utility")->value);
        Node tn;
        tn.op = Op::trait;
        tn.a = v.trait;
        const NodeId trait_node = g().add(std::move(tn));
        v.positive = inline_call(pos_fn, {trait_node}, nullptr);
        v.negative = inline_call(neg_fn, {trait_node}, nullptr);
        out_.values.push_back(std::move(v));
    }
    out_.risk = expr(*property(gd, "risk")->value);
    out_.risk_threshold = expr(*property(gd, "risk_threshold")->value);
    if (const ast::Property* p = property(gd, "prefer"))
        for (const auto& item : p->value->operands) out_.prefer.push_back(behaviours_.at(symbol_named(*item)));
    if (const ast::Property* p = property(gd, "trace"))
        for (const auto& item : p->value->operands) out_.recorded.push_back({item->name.text, definition(symbol_named(*item))});
    knowledge(*cp_.symbols[symbol_named(*property(gd, "knowledge")->value)].decl);
    for (const ValueDesc& v : out_.values) out_.knowledge.schema.intentions.push_back(v.name);
    evaluator(static_cast<std::uint32_t>(&governor - cp_.symbols.data()));
    if (error_.empty()) explanations(*cp_.symbols[symbol_named(*property(gd, "explanations")->value)].decl);
}

void Compiler::evaluator(std::uint32_t governor) {
    const check::EvaluatorInfo* info = nullptr;
    for (const check::EvaluatorInfo& e : cp_.evaluators)
        if (e.governor == governor) info = &e;
    if (!info) {
        fail(fmt::format("governor `{}` has no evaluator", cp_.symbols[governor].name));
        return;
    }
    EvaluatorDesc& e = out_.evaluator;
    e.name = cp_.symbols[info->function].name;
    e.shape = *info;
    e.assessment_slot = new_slot();
    Node a;
    a.op = Op::local;
    a.slot = e.assessment_slot;
    e.verdict = inline_call(info->function, {g().add(std::move(a))}, nullptr);
    const auto threshold = [&](ThresholdDesc::Kind kind, std::uint32_t value, NodeId node) {
        e.thresholds.push_back({kind, value});
        out_.thresholds.push_back(node);
    };
    for (std::uint32_t i = 0; i < out_.values.size(); ++i) {
        threshold(ThresholdDesc::Kind::positive, i, out_.values[i].positive);
        threshold(ThresholdDesc::Kind::negative, i, out_.values[i].negative);
    }
    threshold(ThresholdDesc::Kind::risk, 0, out_.risk_threshold);
}

void Compiler::knowledge(const ast::Decl& d) {
    KnowledgeDesc& k = out_.knowledge;
    k.name = d.name.text;
    k.range = d.range;
    const std::string source = string_property(d, "source", "");
    const std::filesystem::path base = std::filesystem::path(sources_.file(d.range.file).path()).parent_path();
    k.source = (base / source).lexically_normal().string();
    k.schema.id_column = string_property(d, "id", "case_id");
    k.schema.label_column = string_property(d, "label", "acceptability");
    k.schema.intention_column = string_property(d, "intention", "intention");
    if (const ast::Property* p = property(d, "k")) k.schema.k = static_cast<std::size_t>(constant_number(*p->value));
    if (const ast::Property* p = property(d, "accept_ties")) {
        const NodeId n = expr(*p->value);
        k.schema.accept_ties = g().nodes[n].constant.boolean;
    }
    if (const ast::Property* p = property(d, "pandas_floats")) {
        const NodeId n = expr(*p->value);
        k.schema.pandas_json_floats = g().nodes[n].constant.boolean;
    }
    const std::string partition = string_property(d, "partition", "");
    for (const ast::Feature& f : d.features) {
        kb::Feature feature;
        feature.name = f.name.text;
        feature.kind = kb::kind_named(f.kind.text).value_or(kb::Kind::ignored);   // the checker refuses other names
        if (f.transform) {
            feature.transform = kb::transform_named(f.transform->text).value_or(kb::Transform::raw);
            if (!f.transform_args.empty()) {
                const auto& names = kb::entry(feature.transform).params;
                std::array<double, 3> pinned{0, 0, 0};
                for (const ast::Arg& a : f.transform_args)
                    for (std::size_t i = 0; i < names.size(); ++i)
                        if (a.label && a.label->text == names[i]) pinned[i] = constant_number(*a.value);
                feature.pinned = pinned;
            }
        }
        if (feature.name == partition) k.schema.partition = k.schema.features.size();
        k.schema.features.push_back(feature);
        k.queries.push_back(expr(*f.query));
    }
    if (const ast::Property* p = property(d, "weight")) {
        k.distance_slot = new_slot();
        scope_.emplace_back("distance", k.distance_slot);
        k.weight = expr(*p->value);
        scope_.pop_back();
    }
}

void Compiler::explanations(const ast::Decl& d) {
    ExplanationDesc& x = out_.explanations;
    const std::pair<const char*, std::uint32_t*> locals[] = {
        {"action", &x.action_slot},       {"desirability", &x.desirability_slot}, {"rules", &x.rules_slot},
        {"intentions", &x.intentions_slot}, {"others", &x.others_slot},           {"cases", &x.cases_slot},
        {"distances", &x.distances_slot}, {"no_case", &x.no_case_slot}};
    for (const auto& [name, slot] : locals) {
        *slot = new_slot();
        scope_.emplace_back(name, *slot);
    }
    for (const std::string& outcome : out_.enums[out_.evaluator.shape.outcome_enum].members) {
        x.templates.push_back(constant(Value::of_string("")));
        for (const ast::Property& p : d.properties)
            if (p.key.text == outcome) x.templates.back() = expr(*p.value);
    }
    scope_.resize(scope_.size() - std::size(locals));
}

}  // namespace ethos::compiler::detail
