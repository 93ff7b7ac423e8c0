// The checker's driver: the passes in order (`run`), symbols and visibility, `check_symbol` and its cycle guard,
// reserved names and short codes, unused declarations, the dump of a checked program.
#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <utility>

#include "engine/checker/checker_impl.hpp"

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

void CheckedProgram::size_node_tables() {
    const ast::NodeCounts& n = program.nodes;
    expr_types_.assign(n.exprs, types.error());
    bindings_.assign(n.exprs, std::nullopt);
    pattern_bindings_.assign(n.patterns, std::nullopt);
    type_bounds_.assign(n.types, std::nullopt);
    int_bounds_.assign(n.types, std::nullopt);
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

std::string with_article(std::string_view word) {
    const bool vowel = !word.empty() && std::string_view("aeiou").find(word[0]) != std::string_view::npos;
    return (vowel ? "an " : "a ") + std::string(word);
}

std::string unwrap_help(std::string_view optional, std::string_view with_fallback, std::string_view comparison) {
    return fmt::format("unwrap it with a fallback, `{}`, or test it first, `{} != none and {}`", with_fallback, optional, comparison);
}

std::string not_a_behaviour_help(const std::string& name, const std::vector<std::string>& behaviours) {
    if (behaviours.empty()) return "the program declares no behaviour";
    constexpr std::size_t listed = 20;   // a long list is cut: the nearest spelling matters more
    std::string all = fmt::format("{}", fmt::join(behaviours.begin(), behaviours.begin() + static_cast<std::ptrdiff_t>(std::min(listed, behaviours.size())), ", "));
    if (behaviours.size() > listed) all += fmt::format(" and {} more", behaviours.size() - listed);
    const std::string nearest = did_you_mean(name, behaviours);
    return nearest.empty() ? "the behaviours are " + all : nearest + " the behaviours are " + all;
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
                case ast::DeclKind::allow: continue;   // names nothing (allows.cpp)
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
    if (s.uses_numeric_traits) cx.used_numeric_traits = true;
    return s.type;
}

// The chain of definitions below the symbol being checked grows by one that it uses.
void Checker::used_in_chain(std::uint32_t index) {
    const Symbol& s = sym(index);
    if (s.chain > chain_) {
        chain_ = s.chain;
        deepest_ = index;
    }
}

void Checker::check_symbol(std::uint32_t index) {
    Symbol& s = sym(index);
    if (s.checked) {
        used_in_chain(index);
        return;
    }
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
        s.chain = 1;
        used_in_chain(index);
        return;
    }
    checking_.push_back(index);
    // The chain is measured, not the recursion: a chain written in the order it is used (each
    // definition using the one before it) is checked without recursing and must be refused alike.
    const std::size_t outer_chain = chain_;
    const std::optional<std::uint32_t> outer_deepest = deepest_;
    chain_ = 0;
    deepest_.reset();
    std::vector<Local> saved;
    saved.swap(locals_);
    std::vector<Narrowed> saved_narrowed;
    saved_narrowed.swap(narrowed_);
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
    s.uses_numeric_traits = cx.used_numeric_traits;
    // (A `const` naming an input or definition gets E0381, a trait E0386, where the name is.)
    locals_.swap(saved);
    narrowed_.swap(saved_narrowed);
    checking_.pop_back();
    s.checked = true;
    s.chain = chain_ + 1;
    s.deepest = deepest_;
    chain_ = outer_chain;
    deepest_ = outer_deepest;
    if (s.chain > max_definition_depth && !too_deep_reported_) {
        std::string chain = fmt::format("`{}`", s.name);
        if (s.deepest) chain += fmt::format(" → `{}`", sym(*s.deepest).name);
        diags_.error("E0332", s.range,
                     fmt::format("definitions refer to one another more than {} deep here ({} → …)", max_definition_depth, chain),
                     "compute intermediate results in fewer steps");
        too_deep_reported_ = true;
        s.type = types_.error();
    }
    used_in_chain(index);
}

// ---------------------------------------------------------------- declarations

void Checker::check_decl(Symbol& s) {
    switch (s.kind) {
        case SymbolKind::input: {
            s.type = resolve_type(*s.decl->type, s.module);
            check_layout(s.type, s.decl->type->range, fmt::format("input `{}`", s.name));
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

const EvaluatorInfo* Checker::governor_evaluator(std::uint32_t governor) {
    if (!sym(governor).checked) {
        // As at the top level: the governor's expressions see none of the world's locals or
        // narrowings, and its nesting and chains are its own.
        std::vector<Local> locals;
        locals.swap(locals_);
        std::vector<Narrowed> narrowed;
        narrowed.swap(narrowed_);
        const std::size_t depth = std::exchange(expression_depth_, 0), reached = std::exchange(reached_, 0),
                          chain = std::exchange(chain_, 0);
        const std::optional<std::uint32_t> deepest = std::exchange(deepest_, std::nullopt);
        check_symbol(governor);
        locals.swap(locals_);
        narrowed.swap(narrowed_);
        expression_depth_ = depth;
        reached_ = reached;
        chain_ = chain;
        deepest_ = deepest;
    }
    for (const EvaluatorInfo& e : evaluators_)
        if (e.governor == governor) return &e;
    return nullptr;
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
    check_allows();
    if (!diags_.has_errors()) check_expansion();   // it follows the bindings, complete only without errors
    if (!diags_.has_errors()) describe();
    report_unused();
}

CheckedProgram check_program(Program program, const SourceSet& sources, const CheckOptions& options, Diagnostics& diags) {
    CheckedProgram out;
    out.program = std::move(program);
    out.size_node_tables();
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
