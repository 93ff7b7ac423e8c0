// The abstract syntax tree of one module. Every node keeps its source Range; nothing here is
// resolved or typed yet (that is the checker's job), so the tree is exactly what was written,
// minus layout and comments (which the parser keeps aside for the formatter).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grammar/source.hpp"

namespace ethos::ast {

struct Expr;
struct Type;
struct Stmt;
using ExprPtr = std::unique_ptr<Expr>;
using TypePtr = std::unique_ptr<Type>;
using StmtPtr = std::unique_ptr<Stmt>;

struct Name {
    std::string text;
    Range range;
};

// Expressions, patterns and types carry an id, dense per kind, so that what the checker learns
// about a node is kept in tables indexed by it (and survives the tree being copied or moved).
// A parse numbers its nodes from `next` and advances it; the modules of one program share one
// numbering, so ids are unique across the program.
struct NodeCounts {
    std::uint32_t exprs = 0;
    std::uint32_t patterns = 0;
    std::uint32_t types = 0;
};

// ---------------------------------------------------------------- types

enum class TypeKind { number, integer, boolean, string, dist, bin, behaviour, list, named };

struct Type {
    TypeKind kind = TypeKind::number;
    Range range;
    std::uint32_t id = 0;       // see NodeCounts
    bool optional = false;      // `T?`
    Name name;                  // named
    TypePtr element;            // list<element>
    ExprPtr lo, hi;             // `in [lo, hi]` on number and int
};

// ---------------------------------------------------------------- expressions

enum class ExprKind {
    integer, number, string, boolean, none,  // literals
    name,                                     // x
    unary,                                    // -a, not a
    binary,                                   // a + b, a and b, a ?? b, a == b, a in b
    conditional,                              // if c then a else b
    let,                                      // let x = a in b
    match,                                    // match s { p => e, … }
    call,                                     // f(a, name: b)
    reduce,                                   // max(b in d where c: e)
    field,                                    // a.f
    index,                                    // a[i]
    list,                                     // [a, b]
    iterate,                                  // iterate x = a up to n { b }
};

struct StringPart {
    std::string text;  // literal text (escapes already decoded) when expr is null
    ExprPtr expr;      // an interpolated `{expr}`
};

struct Arg {
    std::optional<Name> label;  // `name:` of a named argument
    ExprPtr value;
};

enum class PatternKind { wildcard, none, literal, path };

struct Pattern {
    PatternKind kind = PatternKind::wildcard;
    Range range;
    std::uint32_t id = 0;     // see NodeCounts
    ExprPtr literal;          // literal
    std::vector<Name> path;   // `Enum.member` or `behaviour`
};

struct Arm {
    std::vector<Pattern> patterns;  // alternatives separated by `|`
    ExprPtr value;
    Range range;
};

struct Expr {
    ExprKind kind = ExprKind::none;
    Range range;
    std::uint32_t id = 0;            // see NodeCounts
    std::uint32_t height = 1;        // 1 + the height of the tallest sub-expression; bounded by the parser
    std::string op;                  // operator text for unary/binary: "-", "not", "+", "==", "??", "and", …
    std::int64_t int_value = 0;      // integer
    double number_value = 0.0;       // number
    bool bool_value = false;         // boolean
    std::string spelling;            // integer/number: the literal as written (kept by the formatter)
    std::vector<StringPart> parts;   // string
    Name name;                       // name, field (the field), let/reduce/iterate (the bound variable)
    std::vector<ExprPtr> operands;   // unary: [a]; binary: [a, b]; conditional: [c, a, b]; let: [a, b]; iterate: [a, n, b];
                                     // match: [subject]; call/reduce: [callee]; field: [a]; index: [a, i];
                                     // list: items; reduce also [callee, source, body] and optional where
    ExprPtr where;                   // reduce filter
    std::vector<Arg> args;           // call
    std::vector<Arm> arms;           // match
};

// ---------------------------------------------------------------- statements (scenario half)

enum class StmtKind { let, assign, if_, for_, propose, expr, end };

struct Branch {
    ExprPtr condition;  // null for the final `else`
    std::vector<StmtPtr> body;
    Range range;
};

struct Stmt {
    StmtKind kind = StmtKind::expr;
    Range range;
    Name name;                    // let / for variable
    TypePtr type;                 // let annotation
    std::vector<Name> place;      // assign target `a.b[i].c`: a step `[i]` has an empty name (its range the brackets')
    std::vector<ExprPtr> place_index;   // assign: as long as `place`; the index of a `[i]` step, else null
    std::string op;               // "=", "+=", "-="
    ExprPtr value;                // let/assign value, for source, propose/expr expression, end reason
    std::vector<Branch> branches; // if
    std::vector<StmtPtr> body;    // for
};

// ---------------------------------------------------------------- declarations

struct Property {
    Name key;
    ExprPtr value;
    Range range;
};

struct EnumMember {
    Name name;
    std::optional<std::int64_t> code;
    std::optional<std::string> label;
    Range range;
};

struct Field {
    Name name;
    TypePtr type;
    Range range;
};

struct Param {
    Name name;
    TypePtr type;
    Range range;
};

struct Feature {
    Name name;
    Name kind;                      // categorical | numeric | ignored
    std::optional<Name> transform;  // raw | minmax | yeo_johnson
    std::vector<Arg> transform_args;
    std::optional<Name> column;     // `column "…"`: the case-file column, when not `name`
    ExprPtr query;
    Range range;
};

struct Handler {
    Name event;  // `step` or a behaviour
    std::vector<StmtPtr> body;
    Range range;
};

struct Var {
    Name name;
    TypePtr type;
    ExprPtr init;
    Range range;
};

struct Agent {
    Name name;
    std::string id;
    Range id_range;
    TypePtr receives;  // null: receives nothing
    bool sink = false;
    std::vector<Var> vars;
    std::vector<Handler> handlers;
    Range range;
};

enum class DeclKind {
    import, enum_, record, input, const_, def, fn, behaviour, value, rule,
    traits, character, knowledge, explanations, governor, world, scenario, catalogue, table, allow,
};

enum class RuleMode { forbid, require };

enum class ScenarioItemKind { world, policy, character, set, steps, expect, seed };

struct ScenarioItem {
    ScenarioItemKind kind = ScenarioItemKind::expect;
    Name name;        // world / character / set target
    std::string text; // policy path
    ExprPtr value;    // set / steps / expect / seed
    Range range;
};

// One entry of a catalogue: `1 "doc": "2 REM; 3 SNZ";`. The pattern is kept as text (escapes
// decoded); the checker parses it, pointing into `pattern_range` for its errors.
struct CatalogueItem {
    std::int64_t id = 0;
    Range id_range;
    std::string doc;                 // "" when none
    std::string pattern;
    Range pattern_range;             // the literal, quotes included
    Range range;
};

struct Decl {
    DeclKind kind = DeclKind::def;
    Range range;
    Name name;                       // every declaration but import and traits; rule: its id as text; allow: the code
    // import
    std::string import_path;         // a "relative/file.policy", or empty when import_std is set
    std::vector<Name> import_std;    // std.psrb
    std::optional<Name> alias;
    // enum / record / params
    std::vector<EnumMember> members;
    std::vector<Field> fields;       // record fields, traits (type and doc in Field), fn params
    std::vector<std::string> field_docs;  // traits: one description per field ("" when none)
    // input / const / def / fn
    TypePtr type;                    // declared type or fn return type (may be null)
    ExprPtr value;                   // const/def/fn body, rule `when` (may be null)
    std::string doc;                 // input/behaviour/character/scenario/catalogue/table description, rule text
    std::string short_code;          // behaviour
    Range short_code_range;          // behaviour: the quoted short code
    std::int64_t rule_id = 0;
    RuleMode rule_mode = RuleMode::forbid;
    std::vector<Name> names;         // rule behaviours; explanations: the evaluator after `for`
    // value / character / knowledge / explanations / governor / table
    std::vector<Property> properties;
    // value `for p in people`: a per-person value, the element's name and the list (null: a plain value)
    std::optional<Name> each;
    ExprPtr each_list;
    std::vector<Feature> features;
    // world
    std::vector<Param> params;       // world params (type in Param, default in param_defaults)
    std::vector<ExprPtr> param_defaults;
    ExprPtr steps;
    std::vector<Agent> agents;
    // scenario
    std::vector<ScenarioItem> items;
    // catalogue
    std::vector<CatalogueItem> entries;
    // allow (`allow L001 rule 2 "why";`): `name` is the finding's code
    Name subject_kind;                    // rule | behaviour | knowledge | character, as written
    Name subject;                         // the rule's id as written, or the declaration's name
    std::optional<std::int64_t> subject_id;   // the subject when it is an integer (a rule id)
    std::optional<std::string> reason;    // none: not written
};

struct Comment {
    Range range;   // the whole `// …`, without the line break
};

struct Module {
    std::uint32_t file = 0;
    std::vector<Decl> decls;
    std::vector<Comment> comments;   // in source order
};

}  // namespace ethos::ast
