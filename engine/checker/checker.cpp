// The checker's declaration pass: symbols, visibility across modules, type declarations and the
// governor-half declarations (values, rules, traits, characters, knowledge, explanations, governor).
#include <algorithm>
#include <fmt/format.h>

#include "engine/checker/checker_impl.hpp"
#include "engine/knowledge/feature_kinds.hpp"
#include "grammar/formatter.hpp"

namespace ethos::check {

const char* to_string(SymbolKind kind) {
    switch (kind) {
        case SymbolKind::enumeration: return "enum";
        case SymbolKind::record: return "record";
        case SymbolKind::input: return "input";
        case SymbolKind::constant: return "const";
        case SymbolKind::definition: return "def";
        case SymbolKind::function: return "fn";
        case SymbolKind::behaviour: return "behaviour";
        case SymbolKind::value: return "value";
        case SymbolKind::rule: return "rule";
        case SymbolKind::traits: return "traits";
        case SymbolKind::character: return "character";
        case SymbolKind::knowledge: return "knowledge";
        case SymbolKind::explanations: return "explanations";
        case SymbolKind::governor: return "governor";
        case SymbolKind::world: return "world";
        case SymbolKind::scenario: return "scenario";
        case SymbolKind::catalogue: return "catalogue";
        case SymbolKind::table: return "table";
        case SymbolKind::alias: return "module";
    }
    return "?";
}

std::string CheckedProgram::type_name(TypeId t) const {
    const TypeInfo& i = types.info(t);
    switch (i.kind) {
        case TypeKind::error: return "<error>";
        case TypeKind::unit: return "nothing";
        case TypeKind::number: return "number";
        case TypeKind::integer: return "int";
        case TypeKind::boolean: return "bool";
        case TypeKind::string: return "string";
        case TypeKind::none: return "none";
        case TypeKind::behaviour: return "behaviour";
        case TypeKind::dist: return "dist";
        case TypeKind::bin: return "bin";
        case TypeKind::continuous: return "continuous distribution";
        case TypeKind::threshold: return "threshold";
        case TypeKind::enumeration: return enums[i.ref].name;
        case TypeKind::record: return records[i.ref].name;
        case TypeKind::agent: return "agent " + agents[i.ref].name;
        case TypeKind::list: return "list<" + type_name(i.element) + ">";
        case TypeKind::optional: return type_name(i.element) + "?";
    }
    return "?";
}

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions of
// neighbours (`wiat` is one edit from `wait`).
std::string with_article(std::string_view word) {
    const bool vowel = !word.empty() && std::string_view("aeiou").find(word[0]) != std::string_view::npos;
    return (vowel ? "an " : "a ") + std::string(word);
}

std::string with_article(SymbolKind kind) {
    switch (kind) {  // in words, not keywords: "a function", not "a fn"
        case SymbolKind::record: return "a record type";
        case SymbolKind::constant: return "a constant";
        case SymbolKind::definition: return "a definition";
        case SymbolKind::function: return "a function";
        case SymbolKind::value: return "a stakeholder value";
        case SymbolKind::traits: return "the traits block";
        case SymbolKind::knowledge: return "a knowledge base";
        case SymbolKind::explanations: return "a set of explanations";
        default: return with_article(to_string(kind));
    }
}

// ---------------------------------------------------------------- symbols and visibility

void Checker::collect() {
    for (std::uint32_t m = 0; m < p_.program.modules.size(); ++m) {
        for (const ast::Decl& d : p_.program.modules[m].ast.decls) {
            Symbol s;
            s.module = m;
            s.decl = &d;
            s.name = d.name.text;
            s.range = d.name.range;
            switch (d.kind) {
                case ast::DeclKind::import:
                    if (!d.alias) continue;
                    s.kind = SymbolKind::alias;
                    s.name = d.alias->text;
                    s.range = d.alias->range;
                    break;
                case ast::DeclKind::enum_: s.kind = SymbolKind::enumeration; break;
                case ast::DeclKind::record: s.kind = SymbolKind::record; break;
                case ast::DeclKind::input: s.kind = SymbolKind::input; break;
                case ast::DeclKind::const_: s.kind = SymbolKind::constant; break;
                case ast::DeclKind::def: s.kind = SymbolKind::definition; break;
                case ast::DeclKind::fn: s.kind = SymbolKind::function; break;
                case ast::DeclKind::behaviour: s.kind = SymbolKind::behaviour; break;
                case ast::DeclKind::value: s.kind = SymbolKind::value; break;
                case ast::DeclKind::rule: s.kind = SymbolKind::rule; s.name = "rule " + d.name.text; break;
                case ast::DeclKind::traits: s.kind = SymbolKind::traits; break;
                case ast::DeclKind::character: s.kind = SymbolKind::character; break;
                case ast::DeclKind::knowledge: s.kind = SymbolKind::knowledge; break;
                case ast::DeclKind::explanations: s.kind = SymbolKind::explanations; break;
                case ast::DeclKind::governor: s.kind = SymbolKind::governor; break;
                case ast::DeclKind::world: s.kind = SymbolKind::world; break;
                case ast::DeclKind::scenario: s.kind = SymbolKind::scenario; break;
                case ast::DeclKind::catalogue: s.kind = SymbolKind::catalogue; break;
                case ast::DeclKind::table: s.kind = SymbolKind::table; break;
            }
            symbol_of_decl_[&d] = static_cast<std::uint32_t>(p_.symbols.size());
            p_.symbols.push_back(std::move(s));
        }
    }
}

void Checker::compute_visibility() {
    const std::size_t n = p_.program.modules.size();
    visible_.assign(n, {});
    // A module sees its own declarations and, transitively, those of its unaliased imports.
    for (std::uint32_t m = 0; m < n; ++m) {
        std::vector<std::uint32_t> todo{m};
        std::set<std::uint32_t> seen{m};
        while (!todo.empty()) {
            const std::uint32_t cur = todo.back();
            todo.pop_back();
            for (const Import& imp : p_.program.modules[cur].imports)
                if (!imp.decl->alias && seen.insert(imp.module).second) todo.push_back(imp.module);
        }
        for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
            const Symbol& s = p_.symbols[i];
            // An alias is visible only in the module that declares it.
            if (!seen.contains(s.module) || (s.kind == SymbolKind::alias && s.module != m)) continue;
            visible_[m][s.name].push_back(i);
        }
    }
    // Two different declarations with one name, both visible somewhere: report the later one once.
    std::set<std::pair<std::uint32_t, std::uint32_t>> reported;
    for (std::uint32_t m = 0; m < n; ++m) {
        for (auto& [name, list] : visible_[m]) {
            for (std::size_t i = 1; i < list.size(); ++i) {
                const Symbol& first = p_.symbols[list[0]];
                const Symbol& again = p_.symbols[list[i]];
                // Rule ids (E0344) and a second `traits` block have their own, clearer errors.
                if (again.kind == SymbolKind::rule || again.kind == SymbolKind::traits) continue;
                if (!reported.insert({list[0], list[i]}).second) continue;
                auto& d = diags_.error("E0301", again.range, fmt::format("the name `{}` is declared twice", name),
                                       first.module == again.module
                                           ? "rename one of them"
                                           : "rename one of them, or import one of the modules `as` an alias");
                d.notes.push_back({first.range, "first declared here"});
            }
        }
    }
}

std::vector<std::uint32_t> Checker::lookup_all(std::uint32_t module, const std::string& name) const {
    auto it = visible_[module].find(name);
    return it == visible_[module].end() ? std::vector<std::uint32_t>{} : it->second;
}

std::vector<std::string> Checker::visible_names(std::uint32_t module) const {
    std::vector<std::string> names;
    for (const auto& [name, list] : visible_[module])
        if (!name.starts_with("rule ")) names.push_back(name);
    return names;
}

std::optional<std::uint32_t> Checker::lookup(std::uint32_t module, const std::string& name, Range where, bool report) {
    auto list = lookup_all(module, name);
    if (!list.empty()) return list.front();
    if (report)
        diags_.error("E0300", where, fmt::format("unknown name `{}`", name), did_you_mean(name, visible_names(module)));
    return std::nullopt;
}

// ---------------------------------------------------------------- types

void Checker::declare_types() {
    // Enumerations and records get their table entries first, so that fields may name any of them.
    for (Symbol& s : p_.symbols) {
        if (s.kind == SymbolKind::enumeration) {
            s.index = static_cast<std::uint32_t>(p_.enums.size());
            EnumInfo info{s.name, {}};
            std::map<std::string, Range> seen_names;
            std::map<std::int64_t, Range> seen_codes;
            std::int64_t next = 0;
            for (const ast::EnumMember& m : s.decl->members) {
                if (auto [it, fresh] = seen_names.emplace(m.name.text, m.name.range); !fresh) {
                    auto& d = diags_.error("E0302", m.name.range,
                                           fmt::format("enum `{}` has two members named `{}`", s.name, m.name.text));
                    d.notes.push_back({it->second, "first declared here"});
                }
                const std::int64_t code = m.code.value_or(next);
                if (auto [it, fresh] = seen_codes.emplace(code, m.range); !fresh) {
                    auto& d = diags_.error("E0303", m.range,
                                           fmt::format("enum `{}` gives the code {} to two members", s.name, code));
                    d.notes.push_back({it->second, "first used here"});
                }
                next = code + 1;
                info.members.push_back({m.name.text, code, m.label.value_or(m.name.text)});
            }
            if (s.decl->members.empty())
                diags_.error("E0304", s.range, fmt::format("enum `{}` has no members", s.name));
            p_.enums.push_back(std::move(info));
            s.type = types_.enumeration(s.index);
        } else if (s.kind == SymbolKind::record) {
            s.index = static_cast<std::uint32_t>(p_.records.size());
            p_.records.push_back({s.name, {}});
            s.type = types_.record(s.index);
        }
    }
    for (Symbol& s : p_.symbols) {
        if (s.kind != SymbolKind::record) continue;
        std::map<std::string, Range> seen;
        for (const ast::Field& f : s.decl->fields) {
            if (auto [it, fresh] = seen.emplace(f.name.text, f.name.range); !fresh) {
                auto& d = diags_.error("E0302", f.name.range,
                                       fmt::format("record `{}` has two fields named `{}`", s.name, f.name.text));
                d.notes.push_back({it->second, "first declared here"});
            }
            p_.records[s.index].fields.emplace_back(f.name.text, resolve_type(*f.type, s.module));
        }
    }
    // A record that contains itself through plain fields could never be built.
    for (const Symbol& s : p_.symbols) {
        if (s.kind != SymbolKind::record) continue;
        std::vector<std::uint32_t> todo{s.index};
        std::set<std::uint32_t> seen;
        bool cyclic = false;
        while (!todo.empty() && !cyclic) {
            const std::uint32_t r = todo.back();
            todo.pop_back();
            for (const auto& [fname, ftype] : p_.records[r].fields) {
                if (types_.kind(ftype) != TypeKind::record) continue;
                const std::uint32_t inner = types_.info(ftype).ref;
                if (inner == s.index) cyclic = true;
                else if (seen.insert(inner).second) todo.push_back(inner);
            }
        }
        if (cyclic)
            diags_.error("E0314", s.range, fmt::format("record `{}` contains itself, so no value of it could be built", s.name),
                         "make the field optional (`T?`) or a list");
    }
}

TypeId Checker::resolve_type(const ast::Type& t, std::uint32_t module) {
    TypeId base = types_.error();
    switch (t.kind) {
        case ast::TypeKind::number: base = types_.number(); break;
        case ast::TypeKind::integer: base = types_.integer(); break;
        case ast::TypeKind::boolean: base = types_.boolean(); break;
        case ast::TypeKind::string: base = types_.string(); break;
        case ast::TypeKind::dist: base = types_.dist(); break;
        case ast::TypeKind::bin: base = types_.bin(); break;
        case ast::TypeKind::behaviour: base = types_.behaviour(); break;
        case ast::TypeKind::list: base = types_.list(resolve_type(*t.element, module)); break;
        case ast::TypeKind::named: {
            auto found = lookup_all(module, t.name.text);
            std::optional<std::uint32_t> pick;
            for (std::uint32_t i : found)
                if (sym(i).kind == SymbolKind::enumeration || sym(i).kind == SymbolKind::record) pick = i;
            // Not a keyword: a name only in type position, so `risk_threshold` and a field called
            // `threshold` stay ordinary names.
            if (!pick && found.empty() && t.name.text == "threshold") {
                base = types_.threshold();
                break;
            }
            if (!pick) {
                std::vector<std::string> names{"number", "int", "bool", "string", "dist", "bin", "behaviour", "list", "threshold"};
                for (const Symbol& s : p_.symbols)
                    if ((s.kind == SymbolKind::enumeration || s.kind == SymbolKind::record) && !lookup_all(module, s.name).empty())
                        names.push_back(s.name);
                diags_.error("E0310", t.name.range,
                             found.empty() ? fmt::format("unknown type `{}`", t.name.text)
                                           : fmt::format("`{}` is {}, not a type", t.name.text, with_article(sym(found[0]).kind)),
                             did_you_mean(t.name.text, names));
                return types_.error();
            }
            ++sym(*pick).uses;
            base = sym(*pick).type;
            break;
        }
    }
    if (t.lo) {
        // The constants a bound names are checked first, through the cycle guard: a range naming
        // the constant it types, directly or through others, is E0330, not a range folded from
        // the value it is meant to bound.
        check_constants_named(*t.lo, module);
        check_constants_named(*t.hi, module);
        auto lo = constant_number(*t.lo, module), hi = constant_number(*t.hi, module);
        if (!lo || !hi)
            diags_.error("E0311", t.range, "the bounds of a range must be constant numbers");
        else if (*lo > *hi)
            diags_.error("E0312", t.range, fmt::format("empty range: {} is greater than {}", format_expr(*t.lo), format_expr(*t.hi)));
        else {
            p_.type_bounds[&t] = {*lo, *hi};
            if (t.kind == ast::TypeKind::integer)
                p_.int_bounds[&t] = {int_bound(*t.lo, *lo, module, false), int_bound(*t.hi, *hi, module, true)};
        }
    }
    return t.optional ? types_.optional(base) : base;
}

void Checker::check_constants_named(const ast::Expr& e, std::uint32_t module) {
    if (e.kind == ast::ExprKind::name)
        for (std::uint32_t i : lookup_all(module, e.name.text))
            if (sym(i).kind == SymbolKind::constant) check_symbol(i);
    for (const ast::ExprPtr& operand : e.operands)
        if (operand) check_constants_named(*operand, module);
}

void Checker::check_range_literal(const ast::Type& t, const ast::Expr& value, std::uint32_t module, const char* what) {
    if (!t.lo || !t.hi) return;
    auto v = constant_number(value, module);
    auto lo = constant_number(*t.lo, module), hi = constant_number(*t.hi, module);
    bool out = v && lo && hi && (*v < *lo || *v > *hi);
    // An int against an int range: exactly, since doubles round past 2^53.
    if (auto i = constant_integer(value, module); i && v && lo && hi && t.kind == ast::TypeKind::integer)
        out = *i < int_bound(*t.lo, *lo, module, false) || *i > int_bound(*t.hi, *hi, module, true);
    if (out)
        diags_.error("E0313", value.range,
                     fmt::format("{} {} is outside its range [{}, {}]", what, format_expr(value), format_expr(*t.lo),
                                 format_expr(*t.hi)));
}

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

// ---------------------------------------------------------------- symbols, on demand

TypeId Checker::value_type(std::uint32_t index, Range use, Context& cx) {
    Symbol& s = sym(index);
    ++s.uses;
    if (s.kind == SymbolKind::definition || s.kind == SymbolKind::constant || s.kind == SymbolKind::function) {
        check_symbol(index);
        // Used here, its body nests this much deeper (the compiler and the evaluator recurse into it).
        const std::size_t depth = expression_depth_ + s.height;
        reached_ = std::max(reached_, depth);
        if (depth > max_expression_depth) too_deep(use);
    }
    if (s.per_candidate) cx.used_candidate = true;
    if (s.uses_blackboard || s.kind == SymbolKind::input) cx.used_blackboard = true;
    if (s.uses_traits) cx.used_traits = true;
    return s.type;
}

void Checker::check_symbol(std::uint32_t index) {
    Symbol& s = sym(index);
    if (s.checked) return;
    if (auto it = std::find(checking_.begin(), checking_.end(), index); it != checking_.end()) {
        std::string chain;
        for (auto j = it; j != checking_.end(); ++j) chain += sym(*j).name + " → ";
        chain += s.name;
        diags_.error("E0330", s.range, fmt::format("`{}` is defined in terms of itself: {}", s.name, chain),
                     "definitions and functions may not be recursive");
        return;
    }
    if (s.kind != SymbolKind::definition && s.kind != SymbolKind::constant && s.kind != SymbolKind::function) {
        s.checked = true;
        check_decl(s);
        return;
    }
    // Definitions are checked on demand, so a chain of definitions each using the next recurses;
    // bound it like the parser bounds nesting.
    if (checking_.size() >= max_definition_depth) {
        if (!too_deep_reported_)
            diags_.error("E0332", s.range,
                     fmt::format("definitions refer to one another more than {} deep here (`{}` → `{}` → …)",
                                 max_definition_depth, sym(checking_.front()).name, sym(checking_[1]).name),
                     "compute intermediate results in fewer steps");
        too_deep_reported_ = true;
        s.type = types_.error();
        s.checked = true;
        return;
    }
    checking_.push_back(index);
    std::vector<Local> saved;
    saved.swap(locals_);
    const ast::Decl& d = *s.decl;
    Context cx;
    cx.module = s.module;
    cx.where = s.kind == SymbolKind::definition ? Where::governor : s.kind == SymbolKind::function ? Where::function : Where::constant;
    cx.candidate = s.kind == SymbolKind::definition;
    cx.traits = s.kind == SymbolKind::definition;
    const TypeId declared = d.type ? resolve_type(*d.type, s.module) : types_.error();
    if (s.kind == SymbolKind::function) {
        std::set<std::string> names;
        for (const ast::Field& f : d.fields) {
            if (!names.insert(f.name.text).second)
                diags_.error("E0302", f.name.range, fmt::format("`{}` has two parameters named `{}`", s.name, f.name.text));
            locals_.push_back({f.name.text, resolve_type(*f.type, s.module), f.name.range, true, false});
        }
    }
    // Provisional type for the on-demand cycle guard; replaced below.
    s.type = declared;
    const std::size_t base = expression_depth_, outer = reached_;
    reached_ = base;
    const TypeId body = d.type ? expect_type(*d.value, cx, declared, "the declared type") : expr(*d.value, cx);
    s.height = reached_ - base;
    reached_ = std::max(outer, reached_);
    s.type = d.type ? declared : body;
    if (d.type) check_range_literal(*d.type, *d.value, s.module, "the value");
    s.per_candidate = cx.used_candidate;
    s.uses_blackboard = cx.used_blackboard;
    s.uses_traits = cx.used_traits;
    // (A `const` naming an input or definition gets E0381, a trait E0386, where the name is.)
    locals_.swap(saved);
    checking_.pop_back();
    s.checked = true;
}

// ---------------------------------------------------------------- declarations

void Checker::check_decl(Symbol& s) {
    switch (s.kind) {
        case SymbolKind::input: {
            s.type = resolve_type(*s.decl->type, s.module);
            s.uses_blackboard = true;
            break;
        }
        case SymbolKind::behaviour:
            s.type = types_.behaviour();
            if (s.decl->short_code.empty())
                diags_.error("E0340", s.decl->short_code_range, fmt::format("behaviour `{}` needs a non-empty short code", s.name),
                             "the short code is how timelines show the behaviour, e.g. \"WAIT\"");
            break;
        case SymbolKind::value: check_value(s); break;
        case SymbolKind::rule: check_rule(s); break;
        case SymbolKind::traits: check_traits(s); break;
        case SymbolKind::character: check_character(s); break;
        case SymbolKind::knowledge: check_knowledge(s); break;
        case SymbolKind::explanations: check_explanations(s); break;
        case SymbolKind::governor: check_governor(s); break;
        case SymbolKind::world: world(s); break;
        case SymbolKind::scenario: scenario(s); break;
        case SymbolKind::catalogue: catalogue(s); break;
        case SymbolKind::table: table(s); break;
        default: break;
    }
}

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

void Checker::check_value(Symbol& s) {
    const auto& props = s.decl->properties;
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
    }
    if (const ast::Property* u = property(props, "utility")) {
        Context cx = governor_context(s.module);
        expect_type(*u->value, cx, types_.number(), "a utility");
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
            diags_.error("E0345", n.range, fmt::format("`{}` is not a behaviour", n.text), did_you_mean(n.text, behaviours));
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
        if (!types_.is_numeric(t))
            diags_.error("E0346", f.type->range, fmt::format("trait `{}` must be a number or an int, not {}", f.name.text, type_name(t)));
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
            p_.bindings[&e] = Binding{Binding::Kind::symbol, i, 0};
            return i;
        }
    std::vector<std::string> names;
    for (const Symbol& x : p_.symbols)
        if (x.kind == kind && !lookup_all(module, x.name).empty()) names.push_back(x.name);
    diags_.error("E0363", e.range,
                 found.empty() ? fmt::format("unknown {} `{}`", noun, e.name.text)
                               : fmt::format("`{}` is {}, not a {}", e.name.text, with_article(sym(found[0]).kind), noun),
                 did_you_mean(e.name.text, names));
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
        Context cx;
        cx.module = s.module;
        const TypeId t = expect_type(*p.value, cx, types_.number(), "a trait value");
        if (types_.kind(t) == TypeKind::error) continue;
        if (!constant_number(*p.value, s.module))
            diags_.error("E0348", p.value->range, "a character's trait values must be constant numbers");
        else
            check_range_literal(*it->type, *p.value, s.module, fmt::format("trait `{}` =", p.key.text).c_str());
    }
    for (const ast::Field& f : traits.fields)
        if (!given.contains(f.name.text))
            diags_.error("E0349", s.range, fmt::format("character `{}` gives no value for trait `{}`", s.name, f.name.text));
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
    check_keys(d.properties, {"source", "id", "label", "intention", "k", "weight", "accept_ties", "partition", "pandas_floats"},
               {"source", "label", "intention", "k", "weight"}, what, s.range);
    Context plain;
    plain.module = s.module;
    for (const char* key : {"source", "id", "label", "intention", "partition"})
        if (const ast::Property* p = property(d.properties, key)) {
            expect_type(*p->value, plain, types_.string(), fmt::format("`{}`", key).c_str());
            if (p->value->kind == ast::ExprKind::string && p->value->parts.size() > 1)
                diags_.error("E0350", p->value->range, fmt::format("`{}` must be a plain string", key));
        }
    if (const ast::Property* k = property(d.properties, "k")) {
        expect_type(*k->value, plain, types_.integer(), "`k`");
        if (auto v = constant_number(*k->value, s.module); !v || *v < 1 || *v > 1000)
            diags_.error("E0351", k->value->range, "`k` must be a constant integer from 1 to 1000");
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
    if (const ast::Property* t = property(d.properties, "pandas_floats")) expect_type(*t->value, plain, types_.boolean(), "`pandas_floats`");
    std::map<std::string, Range> seen;
    for (const ast::Feature& f : d.features) {
        if (auto [it, fresh] = seen.emplace(f.name.text, f.name.range); !fresh) {
            auto& diag = diags_.error("E0302", f.name.range, fmt::format("feature `{}` is declared twice", f.name.text));
            diag.notes.push_back({it->second, "first declared here"});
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
        if (types_.kind(q) != TypeKind::error && !accepts(entry.query, types_.kind(q)))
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
        }
    if (d.features.empty()) diags_.error("E0361", s.range, fmt::format("{} declares no features", what));
}

void Checker::check_explanations(Symbol& s) {
    const auto fn = evaluator_of(*s.decl, s.module);
    if (fn || s.decl->names.empty()) {
        const std::vector<std::string> outcomes = fn ? outcomes_of(*fn, s.decl->names.empty() ? s.range : s.decl->names[0].range) : paper_outcomes();
        check_keys(s.decl->properties, outcomes, outcomes, fmt::format("explanations `{}`", s.name), s.range);
    }
    for (const ast::Property& p : s.decl->properties) {
        Context cx;
        cx.where = Where::explanation;
        cx.module = s.module;
        const std::size_t base = locals_.size();
        const TypeId strings = types_.list(types_.string());
        locals_.push_back({"action", types_.string(), p.key.range, true, false});
        locals_.push_back({"desirability", types_.integer(), p.key.range, true, false});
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
                                        "knowledge", "explanations", "prefer", "trace", "evaluator"};
    check_keys(d.properties, keys, {"values", "positive_threshold", "negative_threshold", "risk", "risk_threshold", "knowledge", "explanations"},
               what, s.range);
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
    check_evaluator(s);
}

// ---------------------------------------------------------------- the whole program

void Checker::report_unused() {
    if (!options_.warn_unused || p_.program.modules.empty()) return;
    // Only a complete program (one with a governor or a world) can tell that something is unused.
    bool complete = false;
    for (const Symbol& s : p_.symbols)
        complete |= s.module == 0 && (s.kind == SymbolKind::governor || s.kind == SymbolKind::world);
    // After E0333 the rest of a too-deep chain was not looked at: its uses are unknown.
    if (!complete || too_deep_reported_) return;
    for (const Symbol& s : p_.symbols) {
        if (s.module != 0 || s.uses > 0) continue;
        if (s.kind == SymbolKind::definition || s.kind == SymbolKind::constant || s.kind == SymbolKind::function)
            diags_.warning("W0001", s.range, fmt::format("{} `{}` is never used", to_string(s.kind), s.name),
                           "remove it, or prefix its name with `_`");
    }
}

// Names that only the language may give: a declaration by one of them could never be used as a
// type (the built-in wins), so it is refused where it is made (E0369).
constexpr std::string_view builtin_type_names[] = {"number", "int", "bool", "string", "dist", "bin", "behaviour", "list", "threshold"};

void Checker::check_reserved_and_codes() {
    std::map<std::string, std::uint32_t> codes;   // short code → the behaviour that has it
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        const Symbol& s = sym(i);
        if (s.kind == SymbolKind::enumeration || s.kind == SymbolKind::record) {
            for (std::string_view name : builtin_type_names)
                if (s.name == name)
                    diags_.error("E0369", s.range, fmt::format("`{}` is the name of a built-in type; {} cannot take it", s.name, with_article(s.kind)),
                                 "choose another name");
        }
        // `candidate` and `step` are the language's: a declaration by either name would never be seen.
        const bool value = s.kind == SymbolKind::definition || s.kind == SymbolKind::constant || s.kind == SymbolKind::function ||
                           s.kind == SymbolKind::input;
        if (value && (s.name == "candidate" || s.name == "step"))
            diags_.error("E0387", s.range,
                         fmt::format("`{}` is a name the language gives ({}); {} by that name would never be seen", s.name,
                                     s.name == "candidate" ? "the behaviour being rated" : "the step of a scenario", with_article(s.kind)),
                         "choose another name");
        // Timelines show behaviours by their short codes: two alike would make them ambiguous.
        if (s.kind == SymbolKind::behaviour && s.decl && !s.decl->short_code.empty()) {
            auto [it, fresh] = codes.emplace(s.decl->short_code, i);
            // The same name and code in two modules (a scenario's and its policy's) read alike.
            if (!fresh && sym(it->second).name != s.name) {
                auto& d = diags_.error("E0368", s.decl->short_code_range,
                                       fmt::format("behaviours `{}` and `{}` have the same short code \"{}\"", sym(it->second).name, s.name,
                                                   s.decl->short_code),
                                       "timelines show a behaviour by its short code: give each its own");
                d.notes.push_back({sym(it->second).decl->short_code_range, "the first has it here"});
            }
        }
    }
}

void Checker::run() {
    collect();
    compute_visibility();
    check_reserved_and_codes();
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        if (sym(i).kind != SymbolKind::traits) continue;
        if (traits_symbol_) {
            auto& d = diags_.error("E0301", sym(i).range, "the program declares `traits` twice");
            d.notes.push_back({sym(*traits_symbol_).range, "first declared here"});
        } else {
            traits_symbol_ = i;
        }
    }
    declare_types();
    // Inputs and behaviours first: everything else may refer to them.
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i)
        if (sym(i).kind == SymbolKind::input || sym(i).kind == SymbolKind::behaviour || sym(i).kind == SymbolKind::traits)
            check_symbol(i);
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        const SymbolKind k = sym(i).kind;
        if (k == SymbolKind::input || k == SymbolKind::behaviour || k == SymbolKind::traits || k == SymbolKind::enumeration ||
            k == SymbolKind::record || k == SymbolKind::alias)
            continue;
        check_symbol(i);
    }
    if (!diags_.has_errors()) check_expansion();   // it follows the bindings, complete only without errors
    report_unused();
}

CheckedProgram check_program(Program program, const SourceSet& sources, const CheckOptions& options, Diagnostics& diags) {
    CheckedProgram out;
    out.program = std::move(program);
    Checker(out, sources, options, diags).run();
    return out;
}

std::string dump_checked(const CheckedProgram& program, const SourceSet& sources) {
    std::string out;
    for (const Symbol& s : program.symbols) {
        const SourceFile& f = sources.file(s.range.file);
        const LineCol lc = f.line_col(s.range.begin);
        out += fmt::format("{} {}", to_string(s.kind), s.name);
        if (s.kind == SymbolKind::input || s.kind == SymbolKind::constant || s.kind == SymbolKind::definition ||
            s.kind == SymbolKind::function)
            out += ": " + program.type_name(s.type);
        std::vector<std::string> deps;
        if (s.per_candidate) deps.push_back("candidate");
        if (s.uses_blackboard) deps.push_back("blackboard");
        if (s.uses_traits) deps.push_back("character");
        if (!deps.empty()) out += fmt::format(" [depends on {}]", fmt::join(deps, ", "));
        out += fmt::format("  @{}:{}:{}\n", f.path(), lc.line, lc.column);
    }
    for (const EnumInfo& e : program.enums) {
        out += "enum " + e.name + " =";
        for (const auto& m : e.members) out += fmt::format(" {}({})", m.name, m.code);
        out += "\n";
    }
    for (const RecordInfo& r : program.records) {
        out += "record " + r.name + " =";
        for (const auto& [name, t] : r.fields) out += " " + name + ": " + program.type_name(t) + ";";
        out += "\n";
    }
    for (const AgentInfo& a : program.agents) {
        out += fmt::format("agent {} \"{}\" receives {} =", a.name, a.id, program.type_name(a.receives));
        for (const auto& v : a.vars) out += " " + v.name + ": " + program.type_name(v.type) + ";";
        out += "\n";
    }
    for (const CatalogueInfo& c : program.catalogues)
        for (const CatalogueEntry& e : c.entries)
            out += fmt::format("catalogue {} entry {} = {}\n", program.symbols[c.symbol].name, e.id, pattern_text(e.pattern));
    for (const TableInfo& t : program.tables) {
        std::vector<std::string> scenarios;
        for (std::uint32_t sc : t.scenarios) scenarios.push_back(program.symbols[sc].name);
        out += fmt::format("table {} = catalogue {}; scenarios {}; characters {}\n", program.symbols[t.symbol].name,
                           program.symbols[t.catalogue].name, fmt::join(scenarios, ", "), fmt::join(t.characters, ", "));
    }
    return out;
}

}  // namespace ethos::check
