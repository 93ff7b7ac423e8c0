// The governor half as descriptors (descriptors.hpp): what the compiler needs of each declaration,
// resolved once here where the names, types and defaults are known. Run only without errors, so
// every required property is present and every name is bound.
#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "engine/checker/checker_impl.hpp"
#include "engine/knowledge/feature_kinds.hpp"

namespace ethos::check {

std::uint32_t Checker::bound_symbol(const ast::Expr& e) const { return p_.binding(e)->a; }

std::optional<std::string> Checker::constant_text(const ast::Expr& e, std::uint32_t module, int depth) {
    if (depth > 64) return std::nullopt;  // a constant defined through itself; the cycle is reported elsewhere
    if (e.kind == ast::ExprKind::string) {
        std::string text;
        for (const ast::StringPart& part : e.parts) {
            if (part.expr) return std::nullopt;
            text += part.text;
        }
        return text;
    }
    if (e.kind == ast::ExprKind::name)
        if (const Symbol* s = constant_named(e, module)) return constant_text(*s->decl->value, s->module, depth + 1);
    return std::nullopt;
}

std::optional<bool> Checker::constant_flag(const ast::Expr& e, std::uint32_t module, int depth) {
    if (depth > 64) return std::nullopt;
    switch (e.kind) {
        case ast::ExprKind::boolean: return e.bool_value;
        case ast::ExprKind::unary:
            if (e.op == "not")
                if (auto v = constant_flag(*e.operands[0], module, depth + 1)) return !*v;
            return std::nullopt;
        case ast::ExprKind::name:
            if (const Symbol* s = constant_named(e, module)) return constant_flag(*s->decl->value, s->module, depth + 1);
            return std::nullopt;
        default: return std::nullopt;
    }
}

void Checker::describe() {
    if (traits_symbol_) {
        const Symbol& t = sym(*traits_symbol_);
        for (const ast::Field& f : t.decl->fields) {
            if (auto e = enum_trait_type(f)) {
                const std::uint32_t index = types_.info(*e).ref;
                const double last = static_cast<double>(p_.enums[index].members.size()) - 1;
                p_.traits.push_back({f.name.text, 0.0, std::max(last, 0.0), true, index, f.range});
                continue;
            }
            p_.traits.push_back({f.name.text, constant_number(*f.type->lo, t.module).value_or(0.0),
                                 constant_number(*f.type->hi, t.module).value_or(0.0), f.type->kind == ast::TypeKind::integer,
                                 std::nullopt, f.range});
        }
    }
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        const Symbol& s = sym(i);
        if (s.kind == SymbolKind::character) {
            CharacterInfo c{i, std::vector<double>(p_.traits.size(), 0.0)};
            for (const ast::Property& p : s.decl->properties)
                for (std::size_t t = 0; t < p_.traits.size(); ++t)
                    if (p_.traits[t].name == p.key.text) {
                        const Binding* b = p_.binding(*p.value);
                        c.traits[t] = p_.traits[t].enumeration ? (b && b->kind == Binding::Kind::enum_member ? b->b : 0.0)
                                                               : constant_number(*p.value, s.module).value_or(0.0);
                    }
            p_.characters.push_back(std::move(c));
        } else if (s.kind == SymbolKind::rule) {
            RuleInfo r{i, s.decl->rule_id, s.decl->rule_mode == ast::RuleMode::require, {}, s.decl->value.get()};
            for (const ast::Name& n : s.decl->names)
                for (std::uint32_t b : lookup_all(s.module, n.text))
                    if (sym(b).kind == SymbolKind::behaviour) r.listed.push_back(b);
            p_.rules.push_back(std::move(r));
        }
    }
    std::stable_sort(p_.rules.begin(), p_.rules.end(), [](const RuleInfo& a, const RuleInfo& b) { return a.id < b.id; });
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i)
        if (sym(i).kind == SymbolKind::governor) p_.governors.push_back(describe_governor(i));
}

GovernorInfo Checker::describe_governor(std::uint32_t symbol) {
    const ast::Decl& d = *sym(symbol).decl;
    const auto value_of = [&](const char* key) { return property(d.properties, key)->value.get(); };
    const auto optional_value = [&](const char* key) -> const ast::Expr* {
        const ast::Property* p = property(d.properties, key);
        return p ? p->value.get() : nullptr;
    };
    GovernorInfo g;
    g.symbol = symbol;
    for (const auto& item : value_of("values")->operands) {
        ValueInfo v;
        v.symbol = bound_symbol(*item);
        const ast::Decl& vd = *sym(v.symbol).decl;
        const std::string& trait = property(vd.properties, "trait")->value->name.text;
        for (std::uint32_t t = 0; t < p_.traits.size(); ++t)
            if (p_.traits[t].name == trait) v.trait = t;
        v.utility = property(vd.properties, "utility")->value.get();
        if (vd.each && vd.each_list) {
            v.each = vd.each->text;
            v.each_list = vd.each_list.get();
            if (const ast::Property* w = property(vd.properties, "who")) v.who = w->value.get();
        }
        g.values.push_back(v);
    }
    g.positive_threshold = bound_symbol(*value_of("positive_threshold"));
    g.negative_threshold = bound_symbol(*value_of("negative_threshold"));
    g.risk = optional_value("risk");
    g.risk_threshold = optional_value("risk_threshold");
    g.rules_only = optional_value("rules_only");
    g.tie_break = optional_value("tie_break");
    if (const ast::Expr* k = optional_value("knowledge")) {
        g.has_knowledge = true;
        g.knowledge = describe_knowledge(bound_symbol(*k));
        for (const ValueInfo& v : g.values) g.knowledge.schema.intentions.push_back(sym(v.symbol).name);
    }
    for (EvaluatorInfo& e : evaluators_)
        if (e.governor == symbol) g.evaluator = e;
    g.explanations = bound_symbol(*value_of("explanations"));
    for (const EnumMember& outcome : p_.enums[g.evaluator.shape.outcome_enum].members) {
        const ast::Property* t = property(sym(g.explanations).decl->properties, outcome.name.c_str());
        g.templates.push_back(t ? t->value.get() : nullptr);
    }
    if (const ast::Property* p = property(d.properties, "prefer"))
        for (const auto& item : p->value->operands) g.prefer.push_back(bound_symbol(*item));
    if (const ast::Property* p = property(d.properties, "trace"))
        for (const auto& item : p->value->operands) g.trace.push_back(bound_symbol(*item));
    return g;
}

// The texts a query of type `t` gives the knowledge base (the governor's to_query): an enum
// member's label, a behaviour's name, true or false; nothing when the type allows any text.
std::optional<std::vector<std::string>> Checker::query_domain(TypeId t) const {
    const TypeInfo& info = p_.types.info(p_.types.strip_optional(t));
    std::vector<std::string> out;
    switch (info.kind) {
        case TypeKind::enumeration:
            for (const EnumMember& m : p_.enums[info.ref].members) out.push_back(m.label);
            return out;
        case TypeKind::behaviour:
            for (const Symbol& s : p_.symbols)
                if (s.kind == SymbolKind::behaviour) out.push_back(s.name);
            return out;
        case TypeKind::boolean: return std::vector<std::string>{"false", "true"};
        default: return std::nullopt;
    }
}

KnowledgeInfo Checker::describe_knowledge(std::uint32_t symbol) {
    const Symbol& s = sym(symbol);
    const ast::Decl& d = *s.decl;
    KnowledgeInfo k;
    k.symbol = symbol;
    const auto text = [&](const char* key, std::string& into) {
        const ast::Property* p = property(d.properties, key);
        if (!p) return;
        if (auto t = constant_text(*p->value, s.module))
            into = std::move(*t);
        else
            diags_.error("E0350", p->value->range, fmt::format("`{}` must be a plain string", key));
    };
    text("source", k.source);
    text("id", k.schema.id_column);
    text("label", k.schema.label_column);
    text("intention", k.schema.intention_column);
    std::string partition;
    text("partition", partition);
    if (const ast::Property* p = property(d.properties, "k")) {
        if (auto v = constant_number(*p->value, s.module))
            k.schema.k = static_cast<std::size_t>(*v);
        else
            k.k = p->value.get();
    }
    if (const ast::Property* p = property(d.properties, "select"))   // check_knowledge refused other names
        k.schema.selection = kb::selection_named(p->value->name.text).value_or(kb::Selection::nearest);
    const auto flag = [&](const char* key, bool& into) {
        const ast::Property* p = property(d.properties, key);
        if (!p) return;
        if (auto f = constant_flag(*p->value, s.module))
            into = *f;
        else
            diags_.error("E0350", p->value->range, fmt::format("`{}` must be a constant `true` or `false`", key));
    };
    flag("accept_ties", k.schema.accept_ties);
    flag("pandas_floats", k.schema.pandas_json_floats);
    for (const ast::Feature& f : d.features) {
        kb::Feature feature;
        feature.name = f.column ? f.column->text : f.name.text;   // the case-file column
        feature.kind = kb::kind_named(f.kind.text).value_or(kb::Kind::ignored);   // check_knowledge refused other names
        if (f.transform) {
            feature.transform = kb::transform_named(f.transform->text).value_or(kb::Transform::raw);
            if (!f.transform_args.empty()) {
                const auto& names = kb::entry(feature.transform).params;
                std::array<double, 3> pinned{0, 0, 0};
                for (const ast::Arg& a : f.transform_args)
                    for (std::size_t i = 0; i < names.size(); ++i)
                        if (a.label && a.label->text == names[i]) pinned[i] = constant_number(*a.value, s.module).value_or(0.0);
                feature.pinned = pinned;
            }
        }
        if (kb::entry(feature.kind).coding == kb::Coding::categories) feature.domain = query_domain(p_.type_of(*f.query));
        if (f.name.text == partition) k.schema.partition = k.schema.features.size();
        k.schema.features.push_back(feature);
        k.queries.push_back(f.query.get());
    }
    if (const ast::Property* p = property(d.properties, "weight")) k.weight = p->value.get();
    return k;
}

}  // namespace ethos::check
