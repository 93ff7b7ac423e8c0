// A program: the root file and every module it imports, parsed. The loader builds it; the checker
// reads it and adds what it learns (symbols, types) into a CheckedProgram.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "engine/catalogue/catalogue.hpp"
#include "engine/checker/descriptors.hpp"
#include "engine/checker/types.hpp"
#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"

namespace ethos::check {

// A checked program's catalogues are the catalogue module's, under the names the checker knew them by.
using catalogue::CatalogueEntry;
using catalogue::CatalogueInfo;

inline constexpr std::size_t max_modules = 256;
// All the files of a program together: one file may hold 4 MiB, and a parsed byte costs about
// 160 bytes of syntax tree, so 256 full files would exhaust any machine's memory.
inline constexpr std::size_t max_program_bytes = 8u << 20;

struct Import {
    std::uint32_t module = 0;
    const ast::Decl* decl = nullptr;  // the import declaration
};

struct Module {
    std::uint32_t file = 0;
    std::filesystem::path path;       // canonical, for identity
    bool stdlib = false;
    ast::Module ast;
    std::vector<Import> imports;      // unaliased and aliased, in source order
    std::map<const ast::ScenarioItem*, std::uint32_t> policies;  // a scenario's `policy "…"` → its module
    std::set<const ast::ScenarioItem*> unread_policies;  // … or none: it could not be read (reported once)
};

struct Program {
    std::vector<Module> modules;      // modules[0] is the root
    ast::NodeCounts nodes;            // how many expressions, patterns and types, numbered across the modules
    std::optional<Range> table_policy;   // the root's table `policy: "…"` that every scenario runs with
};

struct LoadOptions {
    // A folder whose .policy files are the standard modules; none: the library's own (stdlib.hpp).
    std::optional<std::filesystem::path> stdlib_dir = std::nullopt;
    // Files given as text (name → text), found by name before the disk is asked.
    const std::vector<std::pair<std::string, std::string>>* files = nullptr;
    // Every scenario's `policy "…"` is replaced by this file (`ethos run --policy`).
    std::optional<std::filesystem::path> policy_override = std::nullopt;
    // Folders searched, in order, for an import or a `policy "…"` that is not beside its file.
    std::vector<std::filesystem::path> import_path = {};
    // The root file must be a regular file, as an import must (a policy `ethos serve` reloads);
    // otherwise it may be a pipe named on the command line (`ethos check /dev/stdin`).
    bool root_regular_only = false;
};

// Reads, parses and links the root file and everything it imports. Problems go to `diags`; the
// program holds every module that could be parsed.
Program load_program(SourceSet& sources, const std::string& root_path, const LoadOptions& options, Diagnostics& diags);

// ---------------------------------------------------------------- what the checker learns

enum class SymbolKind {
    enumeration, record, input, constant, definition, function, behaviour, value, rule, traits, character,
    knowledge, explanations, governor, world, scenario, catalogue, table, alias,
};

const char* to_string(SymbolKind kind);

struct Symbol {
    SymbolKind kind = SymbolKind::definition;
    std::string name;
    Range range;                        // the name in its declaration
    std::uint32_t module = 0;
    const ast::Decl* decl = nullptr;
    TypeId type = 0;                    // value type; fn: return type
    std::uint32_t index = 0;            // enumeration / record table index; alias: module
    bool per_candidate = false;         // its value depends on the candidate behaviour
    bool uses_blackboard = false;       // its value depends on the blackboard
    bool uses_traits = false;           // its value depends on the character
    bool uses_numeric_traits = false;   // on a numeric trait of it (not only on enum traits)
    std::uint32_t uses = 0;
    bool checked = false;
    std::size_t height = 0;             // how deep its body nests, through what it uses (max_expression_depth)
    // The longest chain of definitions, constants and functions from it through what it uses,
    // itself included (max_definition_depth), and the one it uses that begins the longest rest.
    std::size_t chain = 0;
    std::optional<std::uint32_t> deepest;
};

struct EnumMember {
    std::string name;
    std::int64_t code = 0;
    std::string label;
};

struct EnumInfo {
    std::string name;
    std::vector<EnumMember> members;
};

struct RecordInfo {
    std::string name;
    std::vector<std::pair<std::string, TypeId>> fields;
};

struct AgentVar {
    std::string name;
    TypeId type = 0;
};

struct AgentInfo {
    std::string name;
    std::string id;
    std::uint32_t world = 0;            // symbol of the world
    TypeId receives = 0;                // unit() when it receives nothing
    bool sink = false;
    std::vector<AgentVar> vars;
};

// What a name (or a field or call naming a declaration) in an expression turned out to mean.
// Locals are left to later stages, which keep the same scopes.
struct Binding {
    enum class Kind { local, candidate, step, symbol, enum_member, trait, world_param, agent_var, agent };
    Kind kind = Kind::local;
    std::uint32_t a = 0;   // symbol / enum / trait / param / agent index
    std::uint32_t b = 0;   // enum member / agent variable index
};

// A table of behaviour ids: one row per scenario, one column per character (all symbols but the
// characters, which each scenario looks up in its own policy).
struct TableInfo {
    std::uint32_t symbol = 0;
    std::uint32_t catalogue = 0;             // symbol of the catalogue
    std::vector<std::uint32_t> scenarios;    // symbols, in order
    std::vector<std::string> characters;     // names, in order
};

struct CheckedProgram {
    Program program;
    TypeTable types;
    std::vector<Symbol> symbols;
    std::vector<EnumInfo> enums;
    std::vector<RecordInfo> records;
    std::vector<AgentInfo> agents;
    std::map<std::uint32_t, std::vector<TypeId>> world_params;   // world symbol → its params' types
    // Catalogues and tables, in symbol order. `behaviour_id()` calls are bound (binding(), on the
    // call) to the symbol of the catalogue they match against.
    std::vector<CatalogueInfo> catalogues;
    std::vector<TableInfo> tables;
    // The governor half resolved (descriptors.hpp); filled only when the program has no errors.
    std::vector<TraitInfo> traits;           // the `traits` block's fields, in order
    std::vector<CharacterInfo> characters;   // in symbol order
    std::vector<RuleInfo> rules;             // ascending id
    std::vector<GovernorInfo> governors;     // in symbol order
    std::vector<shape::AllowInfo> allows;           // the `allow` declarations, in module and source order

    // The catalogue declared by a symbol, if it was checked.
    const CatalogueInfo* catalogue(std::uint32_t symbol) const {
        for (const CatalogueInfo& c : catalogues)
            if (c.symbol == symbol) return &c;
        return nullptr;
    }

    std::string type_name(TypeId t) const;

    // ------------------------------------------------ what was learnt about each node, by its id

    // An expression's type; the error type for one the checker never reached.
    TypeId type_of(const ast::Expr& e) const { return e.id < expr_types_.size() ? expr_types_[e.id] : types.error(); }
    // What a name, field or call means (names, enum members, traits, called declarations); null
    // when it is a local or was not resolved.
    const Binding* binding(const ast::Expr& e) const { return found(bindings_, e.id); }
    // What a match arm's path names: an enum member or a behaviour.
    const Binding* binding(const ast::Pattern& p) const { return found(pattern_bindings_, p.id); }
    // The range of a `number in [lo, hi]` or `int in [lo, hi]` type written in the program…
    const std::pair<double, double>* bounds(const ast::Type& t) const { return found(type_bounds_, t.id); }
    // …and of an `int in [lo, hi]`, exactly: the ints as written (a bound beyond 2^53 does not
    // round), or the ints inside a bound that is a number.
    const std::pair<std::int64_t, std::int64_t>* int_bounds(const ast::Type& t) const { return found(int_bounds_, t.id); }

    // The checker's writers. The tables are sized from the program's counts; a node numbered
    // beyond them (none the loader makes) grows its table.
    void size_node_tables();
    void set_type(const ast::Expr& e, TypeId t) { slot(expr_types_, e.id, types.error()) = t; }
    void bind(const ast::Expr& e, Binding b) { slot(bindings_, e.id) = b; }
    void bind(const ast::Pattern& p, Binding b) { slot(pattern_bindings_, p.id) = b; }
    void set_bounds(const ast::Type& t, std::pair<double, double> b) { slot(type_bounds_, t.id) = b; }
    void set_int_bounds(const ast::Type& t, std::pair<std::int64_t, std::int64_t> b) { slot(int_bounds_, t.id) = b; }

private:
    // Indexed by node id (ast::NodeCounts), not by address: the tree may be copied or moved.
    std::vector<TypeId> expr_types_;
    std::vector<std::optional<Binding>> bindings_;
    std::vector<std::optional<Binding>> pattern_bindings_;
    std::vector<std::optional<std::pair<double, double>>> type_bounds_;
    std::vector<std::optional<std::pair<std::int64_t, std::int64_t>>> int_bounds_;

    template <typename T>
    static const T* found(const std::vector<std::optional<T>>& table, std::uint32_t id) {
        return id < table.size() && table[id] ? &*table[id] : nullptr;
    }
    template <typename T>
    static T& slot(std::vector<T>& table, std::uint32_t id, T blank = T{}) {
        if (id >= table.size()) table.resize(std::size_t{id} + 1, blank);
        return table[id];
    }
};

struct CheckOptions {
    bool warn_unused = true;
};

// Names, types, duplicates, ranges, cycles and unused definitions. Returns the program with what
// was learnt even when there are errors (for `dump --stage checked`).
CheckedProgram check_program(Program program, const SourceSet& sources, const CheckOptions& options, Diagnostics& diags);

// Renders what the checker learnt: one line per symbol with its kind, type and dependencies.
std::string dump_checked(const CheckedProgram& program, const SourceSet& sources);

}  // namespace ethos::check
