// The governor half's declarations: values, rules, traits, characters, knowledge, explanations, governors; properties.
#include <algorithm>
#include <fmt/format.h>

#include "engine/checker/checker_impl.hpp"
#include "engine/compat/python.hpp"
#include "engine/knowledge/feature_kinds.hpp"

namespace ethos::check {

// ---------------------------------------------------------------- properties

const ast::Property* Checker::property(const std::vector<ast::Property>& props, const char* key) const {
    for (const ast::Property& p : props)
        if (p.key.text == key) return &p;
    return nullptr;
}

void Checker::check_keys(const std::vector<ast::Property>& props, const std::vector<std::string>& allowed,
                         const std::vector<std::string>& required, const std::string& what, Range decl_name) {
    std::map<std::string, Range> seen;
    std::set<std::string> meant;  // required keys a misspelt property probably meant
    for (const ast::Property& p : props) {
        if (std::find(allowed.begin(), allowed.end(), p.key.text) == allowed.end()) {
            std::string list;
            for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
            std::string help = did_you_mean(p.key.text, allowed);
            for (const auto& a : allowed)
                if (!help.empty() && help == did_you_mean(p.key.text, {a})) meant.insert(a);
            diags_.error("E0320", p.key.range, fmt::format("{} has no property `{}`", what, p.key.text),
                         help.empty() ? "the properties are: " + list : help);
        } else if (auto [it, fresh] = seen.emplace(p.key.text, p.key.range); !fresh) {
            auto& d = diags_.error("E0321", p.key.range, fmt::format("property `{}` is given twice", p.key.text));
            d.notes.push_back({it->second, "first given here"});
        }
    }
    std::vector<std::string> missing;
    for (const std::string& r : required)
        if (!seen.contains(r) && !meant.contains(r)) missing.push_back("`" + r + "`");
    if (missing.size() == 1)
        diags_.error("E0322", decl_name, fmt::format("{} needs the property {}", what, missing[0]));
    else if (!missing.empty())
        diags_.error("E0322", decl_name, fmt::format("{} needs the properties {}", what, fmt::join(missing, ", ")));
}

// ---------------------------------------------------------------- declarations

namespace {
Context governor_context(std::uint32_t module) {
    Context cx;
    cx.where = Where::governor;
    cx.module = module;
    cx.candidate = true;
    cx.traits = true;
    return cx;
}
}  // namespace

// A per-person value's list, `for p in people`: a list of the blackboard, the same for every
// candidate, whose element `p` is bound in `utility:` and `who:`.
TypeId Checker::check_each(const Symbol& s) {
    const ast::Decl& d = *s.decl;
    Context cx = governor_context(s.module);
    const TypeId t = expr(*d.each_list, cx);
    if (types_.kind(t) == TypeKind::error) return types_.error();
    bool ok = true;
    if (types_.kind(t) != TypeKind::list) {
        diags_.error("E0720", d.each_list->range,
                     fmt::format("the per-person value `{}` runs over a list, but this is {}", s.name, type_name(t)),
                     "name a `list<…>` of the blackboard, an input or a definition: `value v for p in people { … }`");
        ok = false;
    } else if (cx.used_candidate) {
        diags_.error("E0721", d.each_list->range,
                     fmt::format("the list of the per-person value `{}` depends on `candidate`", s.name),
                     "the persons are the same for every candidate: name a list of the blackboard (an input, or a definition "
                     "that does not read `candidate`), and let the utility read `candidate`");
        ok = false;
    }
    const std::string& name = d.each->text;
    const std::vector<std::uint32_t> seen = lookup_all(s.module, name);
    if (!seen.empty() || name == "candidate" || name == "traits" || name == "step") {
        auto& e = diags_.error("E0724", d.each->range,
                               seen.empty() ? fmt::format("`{}` is a name the language gives; a per-person value's element cannot take it", name)
                                            : fmt::format("`{}` would hide {} of that name in `utility:` and `who:`", name,
                                                          with_article(sym(seen.front()).kind)),
                               "choose another name for the element, e.g. `for person in …`");
        if (!seen.empty()) e.notes.push_back({sym(seen.front()).range, fmt::format("`{}` is declared here", name)});
        ok = false;
    }
    return ok ? types_.info(t).element : types_.error();
}

void Checker::check_value(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const auto& props = d.properties;
    const bool per_person = d.each && d.each_list;
    if (per_person)
        check_keys(props, {"trait", "utility", "who", "text"}, {"trait", "utility"}, fmt::format("value `{}`", s.name), s.range);
    else
        check_keys(props, {"trait", "utility", "text"}, {"trait", "utility"}, fmt::format("value `{}`", s.name), s.range);
    if (const ast::Property* t = property(props, "trait")) {
        const bool is_name = t->value->kind == ast::ExprKind::name;
        const ast::Decl* traits = traits_symbol_ ? sym(*traits_symbol_).decl : nullptr;
        bool found = false;
        std::vector<std::string> names;
        if (traits)
            for (const ast::Field& f : traits->fields) {
                names.push_back(f.name.text);
                found |= is_name && f.name.text == t->value->name.text;
            }
        if (!is_name)
            diags_.error("E0341", t->value->range, "`trait` names one of the character's traits");
        else if (!traits)
            diags_.error("E0342", t->value->range, "no `traits` block is declared in this program");
        else if (!found)
            diags_.error("E0343", t->value->range, fmt::format("there is no trait named `{}`", t->value->name.text),
                         did_you_mean(t->value->name.text, names));
        else
            for (const ast::Field& f : traits->fields)
                if (f.name.text == t->value->name.text)
                    if (auto e = enum_trait_type(f))
                        diags_.error("E0706", t->value->range,
                                     fmt::format("value `{}` weighs enum trait `{}`, but a value's trait must be a number", s.name,
                                                 f.name.text),
                                     fmt::format("its thresholds are numbers computed from the trait; an enum trait's level (`{}`) "
                                                 "is read with `traits.{}` in rules, definitions and `assess:`",
                                                 type_name(*e), f.name.text));
    }
    // A utility is a number, or a `number?`: an optional value, whose `none` says that its
    // stakeholder is absent for that candidate (the governor's values record must then say
    // `utility: number?`, checked with the governor: E0670).
    // A per-person value binds its element in `utility:` and `who:` (its list refused: not at all).
    const TypeId element = per_person ? check_each(s) : types_.error();
    const bool bound = per_person && types_.kind(element) != TypeKind::error;
    if (bound) locals_.push_back({d.each->text, element, d.each->range, true, false});
    if (const ast::Property* u = property(props, "utility"); u && (bound || !per_person)) {
        Context cx = governor_context(s.module);
        const TypeId got = expr(*u->value, cx);
        if (types_.kind(got) != TypeKind::error && !types_.assignable(got, types_.optional(types_.number())))
            diags_.error("E0379", u->value->range, fmt::format("a utility must be number, but this is {}", type_name(got)),
                         "a utility is a number, or a `number?` that is `none` when the value's stakeholder is absent");
    }
    // `who:` names each element; without it, a string is its own name and an enum member its label.
    if (bound) {
        const TypeKind k = types_.kind(element);
        if (const ast::Property* w = property(props, "who")) {
            Context cx = governor_context(s.module);
            const TypeId got = expr(*w->value, cx);
            if (types_.kind(got) != TypeKind::error && got != types_.string())
                diags_.error("E0722", w->value->range,
                             fmt::format("`who` names each element of `{}` with a string, but this is {}", s.name, type_name(got)),
                             fmt::format("e.g. `who: {}.name;`, or `who: label({});` for an enum member", d.each->text, d.each->text));
        } else if (k != TypeKind::string && k != TypeKind::enumeration && k != TypeKind::behaviour) {
            diags_.error("E0723", d.each_list->range,
                         fmt::format("the per-person value `{}` needs `who:` to name each element of its list, which are {}", s.name,
                                     type_name(element)),
                         fmt::format("give it a string per element, e.g. `who: {}.name;` (only strings, enum members and behaviours "
                                     "name themselves)",
                                     d.each->text));
        }
        locals_.pop_back();
    }
    if (const ast::Property* t = property(props, "text")) {
        Context cx;
        cx.module = s.module;
        expect_type(*t->value, cx, types_.string(), "a value's text");
    }
}

void Checker::check_rule(Symbol& s) {
    const ast::Decl& d = *s.decl;
    if (auto [it, fresh] = rule_ids_.emplace(d.rule_id, symbol_of(d)); !fresh) {
        auto& diag = diags_.error("E0344", d.name.range, fmt::format("two rules have the id {}", d.rule_id),
                                  "rule ids identify rules in explanations and must be unique");
        diag.notes.push_back({sym(it->second).range, "the other rule"});
    }
    if (d.value) {
        Context cx = governor_context(s.module);
        expect_type(*d.value, cx, types_.boolean(), "a rule's condition");
    }
    for (const ast::Name& n : d.names) {
        auto found = lookup_all(s.module, n.text);
        auto it = std::find_if(found.begin(), found.end(), [&](std::uint32_t i) { return sym(i).kind == SymbolKind::behaviour; });
        if (it == found.end()) {
            std::vector<std::string> behaviours;
            for (const Symbol& b : p_.symbols)
                if (b.kind == SymbolKind::behaviour) behaviours.push_back(b.name);
            diags_.error("E0345", n.range, fmt::format("`{}` is not a behaviour", n.text), not_a_behaviour_help(n.text, behaviours));
        } else {
            ++sym(*it).uses;
        }
    }
}

void Checker::check_traits(Symbol& s) {
    std::map<std::string, Range> seen;
    for (const ast::Field& f : s.decl->fields) {
        if (auto [it, fresh] = seen.emplace(f.name.text, f.name.range); !fresh) {
            auto& d = diags_.error("E0302", f.name.range, fmt::format("trait `{}` is declared twice", f.name.text));
            d.notes.push_back({it->second, "first declared here"});
        }
        const TypeId t = resolve_type(*f.type, s.module);
        if (types_.kind(t) == TypeKind::error) continue;   // E0310 said why
        if (types_.kind(t) == TypeKind::enumeration) {     // an enum trait: its levels are the enum's members
            if (f.type->lo)
                diags_.error("E0700", f.type->range,
                             fmt::format("trait `{}` is an enum trait of `{}`, which takes no range", f.name.text, type_name(t)),
                             fmt::format("its levels are the members of `{}`: write `{}: {};`", type_name(t), f.name.text, type_name(t)));
            continue;
        }
        if (!types_.is_numeric(t))
            diags_.error("E0346", f.type->range, fmt::format("trait `{}` must be a number or an int, not {}", f.name.text, type_name(t)),
                         "or an enum of the program, whose members are the trait's levels: `control: Control;`");
        else if (!f.type->lo)
            diags_.error("E0347", f.type->range, fmt::format("trait `{}` needs a range, e.g. `number in [0, 10]`", f.name.text),
                         "`tune` searches character space within these ranges");
    }
}

// A property that names a declaration of one kind: its symbol, or nothing after reporting.
std::optional<std::uint32_t> Checker::named_declaration(const ast::Expr& e, std::uint32_t module, SymbolKind kind, const char* noun) {
    if (e.kind != ast::ExprKind::name) {
        diags_.error("E0362", e.range, fmt::format("expected the name of a {}", noun));
        return std::nullopt;
    }
    auto found = lookup_all(module, e.name.text);
    for (std::uint32_t i : found)
        if (sym(i).kind == kind) {
            ++sym(i).uses;
            p_.bind(e, Binding{Binding::Kind::symbol, i, 0});
            return i;
        }
    std::vector<std::string> names;
    for (const Symbol& x : p_.symbols)
        if (x.kind == kind && !lookup_all(module, x.name).empty()) names.push_back(x.name);
    diags_.error("E0363", e.range,
                 found.empty() ? fmt::format("unknown {} `{}`", noun, e.name.text)
                               : fmt::format("`{}` is {}, not a {}", e.name.text, with_article(sym(found[0]).kind), noun),
                 found.empty() ? unknown_name_help(e.name.text, names) : did_you_mean(e.name.text, names));
    return std::nullopt;
}

void Checker::check_character(Symbol& s) {
    if (!traits_symbol_) {
        diags_.error("E0342", s.range, fmt::format("character `{}` needs a `traits` block in the program", s.name));
        return;
    }
    const ast::Decl& traits = *sym(*traits_symbol_).decl;
    std::vector<std::string> names;
    for (const ast::Field& f : traits.fields) names.push_back(f.name.text);
    std::map<std::string, Range> given;
    for (const ast::Property& p : s.decl->properties) {
        auto it = std::find_if(traits.fields.begin(), traits.fields.end(), [&](const ast::Field& f) { return f.name.text == p.key.text; });
        if (it == traits.fields.end()) {
            diags_.error("E0343", p.key.range, fmt::format("there is no trait named `{}`", p.key.text), did_you_mean(p.key.text, names));
            continue;
        }
        if (auto [g, fresh] = given.emplace(p.key.text, p.key.range); !fresh) {
            auto& d = diags_.error("E0321", p.key.range, fmt::format("trait `{}` is given twice", p.key.text));
            d.notes.push_back({g->second, "first given here"});
            continue;
        }
        if (!check_character_value(*it, p, s.module)) continue;
        if (!constant_number(*p.value, s.module))
            diags_.error("E0348", p.value->range, "a character's trait values must be constant numbers");
        else
            check_range_literal(*it->type, *p.value, s.module, fmt::format("trait `{}` =", p.key.text).c_str());
    }
    for (const ast::Field& f : traits.fields)
        if (!given.contains(f.name.text))
            diags_.error("E0349", s.range, fmt::format("character `{}` gives no value for trait `{}`", s.name, f.name.text));
}

std::optional<TypeId> Checker::enum_trait_type(const ast::Field& trait) {
    if (!traits_symbol_ || !trait.type || trait.type->kind != ast::TypeKind::named || trait.type->optional) return std::nullopt;
    for (std::uint32_t i : lookup_all(sym(*traits_symbol_).module, trait.type->name.text))
        if (sym(i).kind == SymbolKind::enumeration) return sym(i).type;
    return std::nullopt;
}

// An enum trait takes a member of its enum, written out (`control: Control.shared;`); a numeric
// trait a number, never a member. Whether a numeric trait's value has the right type, for the
// constant and range checks that follow.
bool Checker::check_character_value(const ast::Field& trait, const ast::Property& p, std::uint32_t module) {
    Context cx;
    cx.module = module;
    const std::optional<TypeId> want = enum_trait_type(trait);
    if (!want && trait.type && trait.type->kind == ast::TypeKind::named) return false;   // E0310 or E0346 at the trait
    const TypeId got = expr(*p.value, cx);
    if (types_.kind(got) == TypeKind::error) return false;
    const Binding* b = p_.binding(*p.value);
    const bool member = b && b->kind == Binding::Kind::enum_member;
    if (!want) {
        const TypeId number = trait_type(trait);
        if (types_.kind(got) == TypeKind::enumeration) {
            diags_.error("E0704", p.value->range,
                         fmt::format("trait `{}` is a number, but this is a member of `{}`", trait.name.text, type_name(got)),
                         fmt::format("give it a number in its range; only an enum trait (`{}: {};`) takes a member", trait.name.text,
                                     type_name(got)));
            return false;
        }
        if (types_.assignable(got, number)) return true;
        diags_.error("E0379", p.value->range, fmt::format("a trait value must be {}, but this is {}", type_name(number), type_name(got)),
                     types_.kind(got) == TypeKind::number && types_.kind(number) == TypeKind::integer
                         ? "convert with `round(x, 0, half_even)`, `floor(x)` or `ceil(x)`"
                         : "");
        return false;
    }
    const EnumInfo& e = p_.enums[types_.info(*want).ref];
    std::vector<std::string> levels;
    for (const EnumMember& m : e.members) levels.push_back(e.name + "." + m.name);
    const std::string hint = fmt::format("the levels of `{}` are {}", trait.name.text, fmt::join(levels, ", "));
    if (types_.kind(got) == TypeKind::enumeration && got != *want) {
        diags_.error("E0703", p.value->range,
                     fmt::format("this is a member of `{}`, but trait `{}` is an enum trait of `{}`", type_name(got), trait.name.text, e.name),
                     hint);
    } else if (got != *want) {
        diags_.error("E0702", p.value->range,
                     fmt::format("trait `{}` is an enum trait of `{}`: give it a member, not {}", trait.name.text, e.name, type_name(got)),
                     hint);
    } else if (!member) {
        diags_.error("E0705", p.value->range,
                     fmt::format("a character's value of enum trait `{}` must be a member written out, such as `{}`", trait.name.text,
                                 levels.empty() ? e.name : levels.front()),
                     hint);
    }
    return false;
}

namespace {
// Whether a feature's query of type kind `k` is one its kind's entry accepts.
bool accepts(const kb::QueryTypes& t, TypeKind k) {
    switch (k) {
    case TypeKind::number: return t.any || t.number;
    case TypeKind::integer: return t.any || t.integer;
    case TypeKind::boolean: return t.any || t.boolean;
    case TypeKind::string: return t.any || t.string;
    case TypeKind::enumeration: return t.any || t.enumeration;
    case TypeKind::behaviour: return t.any || t.behaviour;
    default: return t.any;
    }
}
}  // namespace

// A numeric feature's transform: a known one, with its named parameters, pinned all or none.
void Checker::check_transform(const ast::Feature& f, std::uint32_t module) {
    const std::string& t = f.transform->text;
    const std::optional<kb::Transform> transform = kb::transform_named(t);
    if (!transform) {
        const std::string hint = did_you_mean(t, kb::transform_names());
        diags_.error("E0354", f.transform->range, fmt::format("unknown transform `{}`", t),
                     hint.empty() ? "the transforms are " + kb::listed(kb::transform_names()) : hint);
        return;
    }
    const kb::TransformEntry& entry = kb::entry(*transform);
    const std::vector<std::string> params(entry.params.begin(), entry.params.begin() + static_cast<std::ptrdiff_t>(entry.param_count));
    std::set<std::string> given;
    for (const ast::Arg& a : f.transform_args) {
        if (!a.label || std::find(params.begin(), params.end(), a.label->text) == params.end()) {
            diags_.error("E0355", a.value->range,
                         params.empty() ? fmt::format("`{}` takes no parameters", t)
                                        : fmt::format("`{}` takes named parameters: {}", t, fmt::join(params, ", ")));
            continue;
        }
        given.insert(a.label->text);
        if (!constant_number(*a.value, module))
            diags_.error("E0356", a.value->range, fmt::format("`{}` must be a constant number", a.label->text));
    }
    if (!given.empty() && given.size() != params.size())
        diags_.error("E0357", f.transform->range, fmt::format("a pinned `{}` needs all of: {}", t, fmt::join(params, ", ")));
}

void Checker::check_knowledge(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const std::string what = fmt::format("knowledge base `{}`", s.name);
    check_keys(d.properties, {"source", "id", "label", "intention", "k", "select", "weight", "accept_ties", "partition", "pandas_floats"},
               {"source", "label", "intention", "k", "weight"}, what, s.range);
    Context plain;
    plain.module = s.module;
    for (const char* key : {"source", "id", "label", "intention", "partition"})
        if (const ast::Property* p = property(d.properties, key)) {
            expect_type(*p->value, plain, types_.string(), fmt::format("`{}`", key).c_str());
            if (p->value->kind == ast::ExprKind::string && p->value->parts.size() > 1)
                diags_.error("E0350", p->value->range, fmt::format("`{}` must be a plain string", key));
        }
    // `k`: a constant, checked here, or an int over the blackboard and the candidate, checked per
    // query (a fault of the candidate outside 1..1000).
    if (const ast::Property* k = property(d.properties, "k")) {
        if (auto v = constant_number(*k->value, s.module)) {
            expect_type(*k->value, plain, types_.integer(), "`k`");
            if (*v < 1 || *v > 1000) diags_.error("E0351", k->value->range, "`k` must be an integer from 1 to 1000");
        } else {
            Context cx = governor_context(s.module);
            expect_type(*k->value, cx, types_.integer(), "`k`");
        }
    }
    if (const ast::Property* p = property(d.properties, "select")) {
        const std::string name = p->value->kind == ast::ExprKind::name ? p->value->name.text : "";
        if (!kb::selection_named(name)) {
            const std::string hint = did_you_mean(name, kb::selection_names());
            diags_.error("E0574", p->value->range,
                         name.empty() ? std::string("`select` must name a neighbour selection")
                                      : fmt::format("`select` must name a neighbour selection, not `{}`", name),
                         hint.empty() ? "the selections are " + kb::listed(kb::selection_names()) : hint);
        }
    }
    if (const ast::Property* w = property(d.properties, "weight")) {
        Context cx;
        cx.where = Where::weight;
        cx.module = s.module;
        locals_.push_back({"distance", types_.number(), w->key.range, true, false});
        expect_type(*w->value, cx, types_.number(), "a neighbour's weight");
        locals_.pop_back();
    }
    if (const ast::Property* t = property(d.properties, "accept_ties")) expect_type(*t->value, plain, types_.boolean(), "`accept_ties`");
    if (const ast::Property* t = property(d.properties, "pandas_floats")) {
        expect_type(*t->value, plain, types_.boolean(), "`pandas_floats`");
        require_import(s.module, compat::python::module, "E0471", t->key.range,
                       fmt::format("`pandas_floats` (pandas' reading of decimals) belongs to the standard module `{}`, which this file does not import",
                                   compat::python::module));
    }
    std::map<std::string, Range> seen;
    std::map<std::string, Range> columns;   // the case-file column each feature reads
    for (const ast::Feature& f : d.features) {
        const auto [first, fresh_name] = seen.emplace(f.name.text, f.name.range);
        if (!fresh_name) {
            auto& diag = diags_.error("E0302", f.name.range, fmt::format("feature `{}` is declared twice", f.name.text));
            diag.notes.push_back({first->second, "first declared here"});
        }
        if (f.column && f.column->text.empty())
            diags_.error("E0572", f.column->range, fmt::format("feature `{}` names an empty column", f.name.text),
                         "write the case file's column between the quotes, or leave `column` out to read the column `" +
                             f.name.text + "`");
        const ast::Name& column = f.column ? *f.column : f.name;
        if (auto [it, fresh] = columns.emplace(column.text, column.range); !fresh && fresh_name && !column.text.empty()) {
            auto& diag = diags_.error("E0573", column.range,
                                      fmt::format("feature `{}` reads the column \"{}\", which another feature reads", f.name.text, column.text),
                                      "each column of the case file is one feature");
            diag.notes.push_back({it->second, "read here first"});
        }
        const std::optional<kb::Kind> kind = kb::kind_named(f.kind.text);
        if (!kind) {
            const std::string hint = did_you_mean(f.kind.text, kb::kind_names());
            diags_.error("E0352", f.kind.range, fmt::format("unknown feature kind `{}`", f.kind.text),
                         hint.empty() ? "the kinds are " + kb::listed(kb::kind_names()) : hint);
            continue;
        }
        const kb::KindEntry& entry = kb::entry(*kind);
        if (f.transform && !entry.transforms)
            diags_.error("E0353", f.transform->range, fmt::format("only {} features have a transform; `{}` is {}",
                                                                  kb::kinds_with_transforms(), f.name.text, entry.name));
        if (f.transform && entry.transforms) check_transform(f, s.module);
        Context cx = governor_context(s.module);
        const TypeId q = types_.strip_optional(expr(*f.query, cx));
        bool fits = accepts(entry.query, types_.kind(q));
        if (types_.kind(q) == TypeKind::list && entry.query.list) {   // a set: the elements' texts
            const TypeKind e = types_.kind(types_.info(q).element);
            fits = e == TypeKind::string || e == TypeKind::enumeration || e == TypeKind::behaviour;
        }
        if (types_.kind(q) != TypeKind::error && !fits)
            diags_.error(std::string(entry.query_code), f.query->range,
                         fmt::format("a {} feature's query must be {}, not {}", entry.name, entry.query_wants, type_name(q)));
    }
    if (const ast::Property* part = property(d.properties, "partition"))
        if (part->value->kind == ast::ExprKind::string && part->value->parts.size() == 1) {
            const std::string& name = part->value->parts[0].text;
            if (!seen.contains(name)) {
                std::vector<std::string> names;
                for (const auto& [n, r] : seen) names.push_back(n);
                diags_.error("E0360", part->value->range, fmt::format("`partition` names no feature of `{}`: \"{}\"", s.name, name),
                             did_you_mean(name, names));
            }
            for (const ast::Feature& f : d.features)
                if (f.name.text == name && kb::kind_named(f.kind.text) && kb::entry(*kb::kind_named(f.kind.text)).coding == kb::Coding::set)
                    diags_.error("E0571", part->value->range,
                                 fmt::format("`partition` names the set-valued feature `{}`: a case shares the query's partition by one value", name),
                                 "partition by a categorical feature");
        }
    if (d.features.empty()) diags_.error("E0361", s.range, fmt::format("{} declares no features", what));
}

void Checker::check_explanations(Symbol& s) {
    const auto fn = evaluator_of(*s.decl, s.module);
    bool numeric = false;   // the evaluator's desirability is a number, and so is a template's `desirability`
    if (fn) {
        const std::vector<std::string> outcomes = outcomes_of(*fn, s.decl->names.empty() ? s.range : s.decl->names[0].range, &numeric);
        check_keys(s.decl->properties, outcomes, outcomes, fmt::format("explanations `{}`", s.name), s.range);
    } else if (s.decl->names.empty()) {
        // Their keys are an evaluator's outcomes: without one there is nothing to check them against.
        diags_.error("E0472", s.range, fmt::format("explanations `{}` are for no evaluator", s.name),
                     fmt::format("write `explanations {} for f {{ … }}` with f's outcomes, or `import std.psrb;` for the paper's", s.name));
    }
    for (const ast::Property& p : s.decl->properties) {
        Context cx;
        cx.where = Where::explanation;
        cx.module = s.module;
        const std::size_t base = locals_.size();
        const TypeId strings = types_.list(types_.string());
        locals_.push_back({"action", types_.string(), p.key.range, true, false});
        locals_.push_back({"desirability", numeric ? types_.number() : types_.integer(), p.key.range, true, false});
        locals_.push_back({"rules", types_.list(types_.integer()), p.key.range, true, false});
        locals_.push_back({"intentions", strings, p.key.range, true, false});
        locals_.push_back({"others", strings, p.key.range, true, false});
        locals_.push_back({"cases", types_.list(types_.integer()), p.key.range, true, false});
        locals_.push_back({"distances", types_.list(types_.number()), p.key.range, true, false});
        locals_.push_back({"no_case", types_.string(), p.key.range, true, false});
        expect_type(*p.value, cx, types_.string(), "an explanation");
        locals_.resize(base);
    }
}

void Checker::check_governor(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const std::string what = fmt::format("governor `{}`", s.name);
    const std::vector<std::string> keys{"values", "positive_threshold", "negative_threshold", "risk", "risk_threshold",
                                        "knowledge", "explanations", "prefer", "trace", "evaluator", "rules_only", "assess",
                                        "tie_break"};
    // `risk` and `risk_threshold` come together or not at all; `knowledge` is optional (a governor
    // without one has no expert opinion: its evaluator is told "none", opinion -1).
    check_keys(d.properties, keys, {"values", "positive_threshold", "negative_threshold", "explanations"}, what, s.range);
    const ast::Property* risk = property(d.properties, "risk");
    const ast::Property* risk_threshold = property(d.properties, "risk_threshold");
    // Not when a misspelt key probably meant the missing one: E0320 already says so.
    const char* missing = risk ? "risk_threshold" : "risk";
    const bool misspelt = std::any_of(d.properties.begin(), d.properties.end(), [&](const ast::Property& p) {
        return std::find(keys.begin(), keys.end(), p.key.text) == keys.end() && !did_you_mean(p.key.text, {missing}).empty();
    });
    if ((risk == nullptr) != (risk_threshold == nullptr) && !misspelt) {
        const ast::Property& given = risk ? *risk : *risk_threshold;
        diags_.error("E0550", given.key.range,
                     fmt::format("{} gives `{}` without `{}`", what, given.key.text, missing),
                     "a risk is weighed against its threshold: give both, or neither for a governor without risk");
    }
    auto names_a = [&](const ast::Expr& e, SymbolKind kind, const char* noun) { return named_declaration(e, s.module, kind, noun); };
    auto list_of = [&](const ast::Property& p, SymbolKind kind, const char* noun) {
        if (p.value->kind != ast::ExprKind::list) {
            diags_.error("E0364", p.value->range, fmt::format("`{}` is a list of {}s, e.g. `[a, b]`", p.key.text, noun));
            return;
        }
        std::set<std::string> seen;
        for (const auto& item : p.value->operands) {
            if (names_a(*item, kind, noun) && !seen.insert(item->name.text).second)
                diags_.error("E0365", item->range, fmt::format("`{}` is listed twice", item->name.text));
        }
    };
    if (const ast::Property* p = property(d.properties, "values")) list_of(*p, SymbolKind::value, "value");
    if (const ast::Property* p = property(d.properties, "prefer")) list_of(*p, SymbolKind::behaviour, "behaviour");
    if (const ast::Property* p = property(d.properties, "trace")) list_of(*p, SymbolKind::definition, "definition");
    if (const ast::Property* p = property(d.properties, "knowledge")) names_a(*p->value, SymbolKind::knowledge, "knowledge base");
    if (const ast::Property* p = property(d.properties, "explanations")) names_a(*p->value, SymbolKind::explanations, "set of explanations");
    for (const char* key : {"positive_threshold", "negative_threshold"}) {
        const ast::Property* p = property(d.properties, key);
        if (!p) continue;
        if (auto f = names_a(*p->value, SymbolKind::function, "function")) {
            check_symbol(*f);
            const ast::Decl& fd = *sym(*f).decl;
            const bool ok = fd.fields.size() == 1 && types_.is_numeric(resolve_type(*fd.fields[0].type, sym(*f).module)) &&
                            types_.is_numeric(sym(*f).type);
            if (!ok)
                diags_.error("E0366", p->value->range,
                             fmt::format("`{}` must be a function from a trait to a threshold: fn(number) -> number", key));
        }
    }
    if (const ast::Property* p = property(d.properties, "risk")) {
        Context cx = governor_context(s.module);
        expect_type(*p->value, cx, types_.number(), "the risk");
    }
    if (const ast::Property* p = property(d.properties, "risk_threshold")) {
        Context cx = governor_context(s.module);
        cx.candidate = false;
        expect_type(*p->value, cx, types_.number(), "the risk threshold");
        if (cx.used_blackboard)
            diags_.error("E0367", p->value->range, "the risk threshold depends only on the character, not on the blackboard");
    }
    // The mode: once per decision, over the blackboard (and the character), never a candidate's.
    if (const ast::Property* p = property(d.properties, "rules_only")) {
        Context cx = governor_context(s.module);
        cx.candidate = false;
        expect_type(*p->value, cx, types_.boolean(), "the governor's mode `rules_only`");
    }
    // The tie-break: once per decision, over `recommended` (the recommended behaviours, in the
    // robot's order), giving one of them; never a candidate's. The one place of the governor half
    // that may draw at random, from the decision's seeded generator.
    if (const ast::Property* p = property(d.properties, "tie_break")) {
        Context cx = governor_context(s.module);
        cx.candidate = false;
        cx.draws = true;
        locals_.push_back({"recommended", types_.list(types_.behaviour()), p->key.range, true, false});
        expect_type(*p->value, cx, types_.optional(types_.behaviour()), "the governor's tie-break `tie_break`");
        locals_.pop_back();
    }
    const std::size_t shapes = evaluators_.size();
    check_evaluator(s);
    if (evaluators_.size() > shapes) check_optional_values(s, evaluators_.back());
    if (evaluators_.size() > shapes) check_person_values(s, evaluators_.back());
    // A governor without risk has none to give: its evaluator must not ask for one.
    if (!risk && !risk_threshold && evaluators_.size() > shapes) {
        const EvaluatorInfo& e = evaluators_.back();
        for (AssessmentField f : e.shape.assessment)
            if (f == AssessmentField::risk || f == AssessmentField::risk_threshold) {
                const char* field = f == AssessmentField::risk ? "risk" : "risk_threshold";
                const ast::Property* named = property(d.properties, "evaluator");
                diags_.error("E0551", named ? named->value->range : s.range,
                             fmt::format("the evaluator `{}` reads the assessment's `{}`, but {} has no risk", sym(e.function).name,
                                         field, what),
                             "give the governor `risk:` and `risk_threshold:`, or name an evaluator whose assessment has neither field");
                break;
            }
    }
}

// An optional value (a utility of type `number?`) gives its evaluator `none` for a candidate whose
// stakeholder is absent: the evaluator's values record must be able to hold it.
void Checker::check_optional_values(const Symbol& s, const EvaluatorInfo& e) {
    if (!e.shape.valuation_record || e.shape.utility_optional) return;
    const ast::Property* values = property(s.decl->properties, "values");
    if (!values || values->value->kind != ast::ExprKind::list) return;
    const auto field = std::find(e.shape.valuation.begin(), e.shape.valuation.end(), ValuationField::utility);
    if (field == e.shape.valuation.end()) return;   // the evaluator never sees a utility
    for (const auto& item : values->value->operands) {
        const Binding* b = p_.binding(*item);
        if (!b || sym(b->a).kind != SymbolKind::value) continue;
        check_symbol(b->a);
        if (sym(b->a).decl->each) continue;   // a per-person value's utility is none (check_person_values)
        const ast::Property* u = property(sym(b->a).decl->properties, "utility");
        const TypeId t = u ? p_.type_of(*u->value) : types_.error();
        if (!types_.is_optional(t) && types_.kind(t) != TypeKind::none) continue;   // `utility: none` is always absent
        const RecordInfo& record = p_.records[*e.shape.valuation_record];
        const ast::Decl* decl = nullptr;
        for (const Symbol& r : p_.symbols)
            if (r.kind == SymbolKind::record && r.index == *e.shape.valuation_record) decl = r.decl;
        const auto at = static_cast<std::size_t>(field - e.shape.valuation.begin());
        const bool stdlib = p_.program.modules[sym(e.function).module].stdlib;
        const std::string message =
            fmt::format("the value `{}` may be absent (its utility is {}), but the evaluator `{}` takes `utility: number` in `{}`",
                        item->name.text, type_name(t), sym(e.function).name, record.name);
        if (stdlib || !decl || at >= decl->fields.size()) {
            // A record of the standard library (std.psrb's Algorithm 1 takes plain utilities).
            diags_.error("E0670", item->range, message,
                         fmt::format("`{}` cannot be told `none`: name an evaluator of your own whose values record declares "
                                     "`utility: number?`, or give the value a number for every candidate",
                                     sym(e.function).name));
        } else {
            auto& d = diags_.error("E0670", decl->fields[at].type->range, message,
                                   fmt::format("write `utility: number?` in the record `{}`, and in the evaluator {}", record.name,
                                               unwrap_help("v.utility", "(v.utility ?? 0.0) >= v.positive", "v.utility >= v.positive")));
            d.notes.push_back({u->value->range, fmt::format("the utility of `{}` may be `none`", item->name.text)});
        }
        return;   // once per governor
    }
}

// A per-person value (`value v for p in people`) gives its evaluator one utility per element of
// its list, in the values record's `each: list<P>`; the value's own `utility` is `none`, since it
// has no single one. The records must be able to hold both.
void Checker::check_person_values(const Symbol& s, const EvaluatorInfo& e) {
    const ast::Property* values = property(s.decl->properties, "values");
    if (!values || values->value->kind != ast::ExprKind::list) return;
    const ast::Decl* valuation = nullptr;   // the values record's declaration, when the policy's
    if (e.shape.valuation_record)
        for (const Symbol& r : p_.symbols)
            if (r.kind == SymbolKind::record && r.index == *e.shape.valuation_record) valuation = r.decl;
    const bool stdlib = p_.program.modules[sym(e.function).module].stdlib;
    const std::string& evaluator = sym(e.function).name;
    auto field_at = [&](const ast::Decl* record, const char* name) -> const ast::Field* {
        if (!record) return nullptr;
        for (const ast::Field& f : record->fields)
            if (f.name.text == name) return &f;
        return nullptr;
    };
    for (const auto& item : values->value->operands) {
        const Binding* b = p_.binding(*item);
        if (!b || sym(b->a).kind != SymbolKind::value || !sym(b->a).decl->each) continue;
        check_symbol(b->a);   // its utility's type, whichever of the two is checked first
        const ast::Decl& vd = *sym(b->a).decl;
        const ast::Property* u = property(vd.properties, "utility");
        const TypeId t = u ? p_.type_of(*u->value) : types_.error();
        const bool optional = types_.is_optional(t) || types_.kind(t) == TypeKind::none;
        const bool has_each = std::find(e.shape.valuation.begin(), e.shape.valuation.end(), ValuationField::each) != e.shape.valuation.end();
        if (!has_each) {
            const std::string record = e.shape.valuation_record ? p_.records[*e.shape.valuation_record].name : std::string("stake");
            const std::string message =
                e.shape.valuation_record
                    ? fmt::format("the per-person value `{}` gives one utility per element of its list, but the evaluator `{}` "
                                  "has no `each` in `{}` to be told them",
                                  item->name.text, evaluator, record)
                    : fmt::format("the per-person value `{}` gives one utility per element of its list, but the evaluator `{}` "
                                  "is told no values",
                                  item->name.text, evaluator);
            const std::string person = fmt::format("record person {{ who: string, utility: {} }}", optional ? "number?" : "number");
            const std::string help =
                stdlib ? fmt::format("`{}` cannot be told a value per person: name an evaluator of your own whose values record "
                                     "declares `each: list<person>`, with `{}`",
                                     evaluator, person)
                       : fmt::format("add `each: list<person>` to the record `{}`, with `{}`, and aggregate it in the evaluator, "
                                     "e.g. `min(x in v.each: x.utility)`",
                                     record, person);
            diags_.error("E0725", !stdlib && valuation ? valuation->name.range : item->range, message, help);
            return;   // once per governor
        }
        // The value's own utility is `none`: a record that declares `utility` must say `number?`.
        if (std::find(e.shape.valuation.begin(), e.shape.valuation.end(), ValuationField::utility) != e.shape.valuation.end() && !e.shape.utility_optional) {
            const ast::Field* f = field_at(valuation, "utility");
            auto& d = diags_.error("E0727", f ? f->type->range : item->range,
                                   fmt::format("the per-person value `{}` has no single utility (its evaluator is told `none` for it), "
                                               "but `{}` declares `utility: number`",
                                               item->name.text, p_.records[*e.shape.valuation_record].name),
                                   "write `utility: number?` there; a per-person value's utilities are in `each`");
            if (f) d.notes.push_back({item->range, fmt::format("`{}` is a per-person value", item->name.text)});
            return;
        }
        // A person's utility may be none: the person record must say `utility: number?`.
        if (optional && !e.shape.person_utility_optional &&
            std::find(e.shape.person.begin(), e.shape.person.end(), PersonField::utility) != e.shape.person.end()) {
            const ast::Decl* pd = nullptr;
            for (const Symbol& r : p_.symbols)
                if (r.kind == SymbolKind::record && e.shape.person_record && r.index == *e.shape.person_record) pd = r.decl;
            const ast::Field* f = field_at(pd, "utility");
            auto& d = diags_.error("E0727", f ? f->type->range : item->range,
                                   fmt::format("a person's utility of `{}` may be `none` (it is {}), but `{}` declares `utility: number`",
                                               item->name.text, type_name(t), p_.records[*e.shape.person_record].name),
                                   "write `utility: number?` there, and unwrap it in the evaluator, "
                                   "`min(x in v.each where x.utility != none: x.utility ?? 0.0)`");
            if (u) d.notes.push_back({u->value->range, fmt::format("the utility of `{}` may be `none`", item->name.text)});
            return;
        }
    }
}

}  // namespace ethos::check
