// The checker's working state, shared by its parts: the driver, symbols and the cycle guard (checker.cpp), types
// and constant folding (type_resolution.cpp), the governor half's declarations (declarations.cpp), expressions
// (expressions.cpp, expression_names.cpp, expression_calls.cpp, with ExprChecker in expressions_impl.hpp), the
// scenario half (statements.cpp), the evaluator's shape (evaluator.cpp), the graph's size (expansion.cpp) and the
// descriptors the compiler reads (describe.cpp).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/checker/program.hpp"
#include "engine/checker/stdlib.hpp"
#include "grammar/suggest.hpp"

namespace ethos::check {

inline constexpr std::size_t max_definition_depth = 200;
// Records and lists nested in the type of an input or a world's param (E0316), as the parser
// bounds the nesting of a type it reads (E0101).
inline constexpr std::size_t max_layout_depth = 96;
// Expressions inside the definitions they use, counted together: a definition is checked where it
// is first used, so the checker (and the compiler after it) recurse through all of them at once.
inline constexpr std::size_t max_expression_depth = 1000;
// The evaluation graph of a whole program, every call of a function expanded (expansion.cpp, E0334).
inline constexpr std::uint64_t max_graph_nodes = 1'000'000;

// What an expression may refer to, besides locals and constants.
enum class Where {
    constant,     // constants, ranges, character values, params' defaults: literals and consts only
    function,     // a fn body: its parameters and constants
    governor,     // defs, rules, utilities: the blackboard (and the candidate when `candidate` is set)
    weight,       // a knowledge base's weight: `distance`
    explanation,  // a template: the outcome of one candidate's evaluation
    world,        // an agent's variable initialiser: params
    statement,    // a handler: params, the agent's variables, other agents, `step`
    expectation,  // a scenario's expect: the finished run
};

struct Context {
    Where where = Where::constant;
    std::uint32_t module = 0;
    bool candidate = false;               // `candidate` is in scope
    bool traits = false;                  // `traits.x` is in scope
    bool draws = false;                   // random draws are allowed: the governor's `tie_break:` (its seeded generator)
    std::optional<std::uint32_t> world;   // world symbol (world/statement/expectation)
    std::optional<std::uint32_t> agent;   // agents index of the agent whose handler this is
    // Filled while checking: what the expression turned out to depend on.
    bool used_candidate = false;
    bool used_blackboard = false;
    bool used_traits = false;
    bool used_numeric_traits = false;     // a trait that is not an enum trait (E0620 allows enum traits in enum fields)
};

struct Local {
    std::string name;
    TypeId type = 0;
    Range range;
    bool used = false;
    bool assignable = false;
};

// A path that a `none` test narrows where it holds: in `p != none and e`, `e` reads `p` (a name
// or its fields, `v.utility`) as its plain type (narrowing.cpp).
struct Narrowed {
    std::string path;                   // "v.utility"
    std::optional<std::size_t> local;   // the root's local (index into the locals), else a symbol
    TypeId type = 0;                    // the plain type
};

class Checker {
public:
    Checker(CheckedProgram& out, const SourceSet& sources, const CheckOptions& options, Diagnostics& diags)
        : p_(out), types_(out.types), sources_(sources), options_(options), diags_(diags) {}

    void run();

    // ------------------------------------------------ expressions (expressions.cpp, type_resolution.cpp)
    TypeId expr(const ast::Expr& e, Context& cx);
    TypeId expect_type(const ast::Expr& e, Context& cx, TypeId want, const char* what);
    std::optional<double> constant_number(const ast::Expr& e, std::uint32_t module);
    std::optional<double> constant_number(const ast::Expr& e, std::uint32_t module, int depth);
    // The exact value of a constant expression of ints (literals, constants, + - * % and negation,
    // none overflowing), or none when it is not one.
    // The constant a name refers to (one with a value, not the name's own declaration), or null.
    const Symbol* constant_named(const ast::Expr& name, std::uint32_t module);
    std::optional<std::int64_t> constant_integer(const ast::Expr& e, std::uint32_t module, int depth = 0);
    // The ints of a range, exactly: `int_bound(*t.lo, lo, module, false)`.
    std::int64_t int_bound(const ast::Expr& e, double folded, std::uint32_t module, bool upper);

    // ------------------------------------------------ statements (statements.cpp)
    void world(Symbol& s);
    std::map<std::string, Range> world_params(const Symbol& s, std::uint32_t world_index);
    void world_steps(const Symbol& s);
    std::vector<std::uint32_t> world_agents(const Symbol& s, std::uint32_t world_index, const std::map<std::string, Range>& params);
    AgentInfo agent_info(const ast::Agent& a, std::uint32_t module, std::uint32_t world_index);
    void agent_bodies(const Symbol& s, const ast::Agent& a, std::uint32_t world_index, std::uint32_t agent);
    void handler_event(const ast::Handler& h, std::uint32_t module);
    std::optional<std::uint32_t> named_declaration(const ast::Expr& e, std::uint32_t module, SymbolKind kind, const char* noun);
    void scenario(Symbol& s);
    struct ScenarioHead {
        std::optional<std::uint32_t> world;    // the world's symbol
        std::optional<std::uint32_t> policy;   // the module of its `policy "…"`
        bool policy_unread = false;            // it names one that could not be read: its characters are unknown
        bool world_given = false;              // `world …;` was written, found or not
    };
    ScenarioHead scenario_head(const Symbol& s);
    void scenario_character(const ast::ScenarioItem& item, std::uint32_t where, bool in_policy);
    void scenario_set(const ast::ScenarioItem& item, std::uint32_t world_sym, Context& cx);
    void catalogue(Symbol& s);
    void table(Symbol& s);
    bool table_policy(const Symbol& s, const ast::Property& p);
    const std::vector<ast::ExprPtr>* table_list(const ast::Property& p, const char* example, const std::string& what);
    std::vector<std::uint32_t> table_scenarios(const std::vector<ast::ExprPtr>& items, std::uint32_t module);
    std::vector<std::string> table_characters(const std::vector<ast::ExprPtr>& items, const std::vector<std::uint32_t>& scenarios);
    void table_character(const ast::Expr& item, const std::vector<std::uint32_t>& scenarios);

    void check_reserved_and_codes();   // E0368, E0369, E0387

    // ------------------------------------------------ `allow` of lint findings (allows.cpp)
    void check_allows();   // E0480–E0483; fills CheckedProgram::allows

    // ------------------------------------------------ the graph's size (expansion.cpp)
    void check_expansion();

    // ------------------------------------------------ descriptors (describe.cpp)
    void describe();   // fills traits, characters, rules and governors; only without errors

private:
    friend class ExprChecker;
    struct Heaviest {
        std::uint32_t fn = 0;
        std::uint64_t size = 0;
    };
    std::uint64_t expanded_size(const ast::Expr& e, Heaviest& heaviest);
    std::uint64_t function_size(std::uint32_t fn);
    std::uint64_t statements_size(const std::vector<ast::StmtPtr>& body, Heaviest& heaviest);
    std::map<std::uint32_t, std::uint64_t> function_sizes_;
    CheckedProgram& p_;
    TypeTable& types_;
    const SourceSet& sources_;
    const CheckOptions& options_;
    Diagnostics& diags_;

    std::vector<std::map<std::string, std::vector<std::uint32_t>>> visible_;  // per module: name → symbols
    std::vector<Local> locals_;
    std::vector<Narrowed> narrowed_;        // the none tests that hold where an expression is checked
    std::vector<std::uint32_t> checking_;   // symbols whose bodies are being checked (cycle detection)
    std::map<const ast::Decl*, std::uint32_t> symbol_of_decl_;
    std::optional<std::uint32_t> traits_symbol_;
    std::map<std::int64_t, std::uint32_t> rule_ids_;
    struct TablePolicy {
        std::string text;
        Range range;
    };
    std::optional<TablePolicy> table_policy_;   // the first table's `policy` (E0462)
    bool too_deep_reported_ = false;
    void too_deep(Range where);             // E0333, once
    std::size_t expression_depth_ = 0;      // Checker::expr calls in progress
    std::size_t reached_ = 0;               // the deepest nesting in the symbol being checked, uses included
    std::size_t chain_ = 0;                 // the longest chain of definitions the symbol being checked uses
    std::optional<std::uint32_t> deepest_;  // the one that begins it
    void used_in_chain(std::uint32_t index);
    // Records that contain themselves through plain fields (E0314).
    std::set<std::uint32_t> unbuildable_;
    // What check_layout found of each record: the depth of its tree, or the record it reaches that
    // contains itself (and that cycle, as text).
    struct Layout {
        std::uint8_t state = 0;
        std::size_t depth = 0;
        std::uint32_t cycle = 0;
        std::string path;
    };
    std::vector<Layout> layout_;

    // checker.cpp, type_resolution.cpp (declare_types) and declarations.cpp (check_value … check_governor)
    void collect();
    void compute_visibility();
    void declare_types();
    void check_symbol(std::uint32_t index);
    void check_decl(Symbol& s);
    void check_value(Symbol& s);
    void check_optional_values(const Symbol& s, const EvaluatorInfo& e);   // E0670
    // A per-person value's list (`for p in people`): its element type, error when it is refused.
    TypeId check_each(const Symbol& s);
    void check_person_values(const Symbol& s, const EvaluatorInfo& e);     // E0725, E0727
    void check_rule(Symbol& s);
    void check_traits(Symbol& s);
    void check_character(Symbol& s);
    void check_knowledge(Symbol& s);
    void check_transform(const ast::Feature& f, std::uint32_t module);
    void check_explanations(Symbol& s);
    void check_governor(Symbol& s);
    // evaluator.cpp
    std::vector<EvaluatorInfo> evaluators_;   // one per governor whose evaluator checked
    void check_evaluator(Symbol& governor);
    std::optional<std::uint32_t> default_evaluator() const;   // std.psrb's `psrb`, when loaded
    // The evaluator a governor or an explanations set (`for f`) names, or the default.
    std::optional<std::uint32_t> evaluator_of(const ast::Decl& d, std::uint32_t module);
    // describe.cpp
    std::uint32_t bound_symbol(const ast::Expr& e) const;   // the declaration a checked name names
    std::optional<std::string> constant_text(const ast::Expr& e, std::uint32_t module, int depth = 0);
    std::optional<bool> constant_flag(const ast::Expr& e, std::uint32_t module, int depth = 0);
    GovernorInfo describe_governor(std::uint32_t symbol);
    KnowledgeInfo describe_knowledge(std::uint32_t symbol);
    std::optional<std::vector<std::string>> query_domain(TypeId t) const;
    // `assess`: the governor's `assess:` property (null: none), its expressions checked in the
    // governor's `module`. `lenient`: fields the governor does not know are taken as assessed ones
    // (for an explanations set, which has no governor).
    std::optional<EvaluatorInfo> evaluator_shape(std::uint32_t fn, Range where, const ast::Property* assess = nullptr,
                                                 bool lenient = false, std::uint32_t module = 0);
    // The governor's `assess: R(field: e, …)`: its labelled arguments, checked against the
    // assessment record `R` (E0530–E0533); null when it is not of that form.
    const std::vector<ast::Arg>* assess_arguments(const ast::Property& assess, const RecordInfo& assessment);
    // Its outcome enum's members; `number` (when given) is told whether its desirability is a number.
    std::vector<std::string> outcomes_of(std::uint32_t fn, Range where, bool* number = nullptr);
    void report_unused();

public:
    // Shared helpers.
    TypeId resolve_type(const ast::Type& t, std::uint32_t module);
    // E0315, E0316: whether a value of `t` has a blackboard's fixed, finite shape (an input's
    // type, a world's param's); `what` names it ("input `tree`").
    void check_layout(TypeId t, Range where, const std::string& what);
    // What a value of a trait must be: an int for an `int in [lo, hi]` trait (2.5 is none of its
    // values), else a number. Characters and scenarios' `set` of a trait give it.
    // An enum trait's value is a member of its enum (its type then).
    TypeId trait_type(const ast::Field& trait) {
        if (auto e = enum_trait_type(trait)) return *e;
        return trait.type && trait.type->kind == ast::TypeKind::integer ? types_.integer() : types_.number();
    }
    // The enum of an enum trait (`control: Control;`), found without reporting (check_traits reports).
    std::optional<TypeId> enum_trait_type(const ast::Field& trait);
    // A character's value of a trait: E0702–E0705 for an enum trait or a member; whether a numeric
    // trait's value has its type (E0379 otherwise), for the constant and range checks.
    bool check_character_value(const ast::Field& trait, const ast::Property& p, std::uint32_t module);
    std::optional<std::uint32_t> lookup(std::uint32_t module, const std::string& name, Range where, bool report);
    std::vector<std::uint32_t> lookup_all(std::uint32_t module, const std::string& name) const;
    Symbol& sym(std::uint32_t i) { return p_.symbols[i]; }
    // The type of a symbol used as a value, checking its body first when needed.
    TypeId value_type(std::uint32_t index, Range use, Context& cx);
    std::string type_name(TypeId t) const { return p_.type_name(t); }
    std::vector<std::string> visible_names(std::uint32_t module) const;
    void check_range_literal(const ast::Type& t, const ast::Expr& value, std::uint32_t module, const char* what);
    // Checks every constant that `e` names (the bounds of a range), so that cycles through them are found.
    void check_constants_named(const ast::Expr& e, std::uint32_t module);
    const TypeTable& types() const { return types_; }
    TypeTable& types() { return types_; }
    Diagnostics& diags() { return diags_; }
    CheckedProgram& out() { return p_; }
    std::vector<Local>& locals() { return locals_; }
    std::vector<Narrowed>& narrowed() { return narrowed_; }
    // The evaluator of `governor`, checking the governor first when it is not yet (as at the top
    // level, from a world's `last_verdict`); null when its evaluator was refused (and said so).
    const EvaluatorInfo* governor_evaluator(std::uint32_t governor);
    std::optional<std::uint32_t> traits_symbol() const { return traits_symbol_; }
    const SourceSet& sources() const { return sources_; }
    // Property lists of value/governor/knowledge: report unknown and missing keys.
    void check_keys(const std::vector<ast::Property>& props, const std::vector<std::string>& allowed,
                    const std::vector<std::string>& required, const std::string& what, Range decl_name);
    const ast::Property* property(const std::vector<ast::Property>& props, const char* key) const;
    std::uint32_t symbol_of(const ast::Decl& d) const { return symbol_of_decl_.at(&d); }
    // Opt-ins (opt_in.cpp): whether `module` itself imports the standard module `dotted`
    // ("std.compat.python"); if not, `code` at `where` with the import as help.
    bool imports_std(std::uint32_t module, std::string_view dotted) const;
    bool require_import(std::uint32_t module, std::string_view std_module, const char* code, Range where, std::string message);
};

// "an input", "a definition", "a knowledge base".
std::string with_article(SymbolKind kind);
std::string with_article(std::string_view word);  // "a record", "an int"
// The help of a name that is not a behaviour: the nearest spelling, and the behaviours there are.
std::string not_a_behaviour_help(const std::string& name, const std::vector<std::string>& behaviours);
// How to compare an optional number `optional` (written as in the source): "unwrap it with a
// fallback, `with_fallback`, or test it first, `optional != none and comparison`" (the test
// narrows it: narrowing.cpp).
std::string unwrap_help(std::string_view optional, std::string_view with_fallback, std::string_view comparison);

}  // namespace ethos::check
