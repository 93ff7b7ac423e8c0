// What the checker resolved of the governor half, once: each declaration's properties typed,
// defaulted and turned into symbol indices, numbers folded, a knowledge base's schema built. The
// compiler lowers the expressions these point at; it never looks a property up by its key nor
// repeats a default. Filled only for a program without errors (describe.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/knowledge/schema.hpp"
#include "engine/shape/evaluator.hpp"
#include "engine/shape/lint_codes.hpp"
#include "grammar/ast.hpp"

namespace ethos::check {

// A field of the `traits` block: a dimension of character space.
struct TraitInfo {
    std::string name;
    double lo = 0, hi = 0;
    bool integer = false;                     // declared `int in [lo, hi]`; an enum trait too
    // An enum trait (`control: Control;`): its enum's index. Its levels are the enum's members,
    // held as their indices, so lo is 0 and hi the last member's index.
    std::optional<std::uint32_t> enumeration;
    Range range;                              // the declaration, `control: Control "…";`
};

struct CharacterInfo {
    std::uint32_t symbol = 0;
    std::vector<double> traits;               // aligned with CheckedProgram::traits; an enum trait: the member's index
};

struct RuleInfo {
    std::uint32_t symbol = 0;
    std::int64_t id = 0;
    bool require = false;                     // broken by every behaviour not listed
    std::vector<std::uint32_t> listed;        // behaviour symbols
    const ast::Expr* when = nullptr;          // null: always
};

struct ValueInfo {
    std::uint32_t symbol = 0;
    std::uint32_t trait = 0;                  // index into CheckedProgram::traits
    const ast::Expr* utility = nullptr;
    // A per-person value (`for p in people`): the element's name, the list, and `who:` (null: the
    // element names itself, a string or an enum member's label); each_list null: a plain value.
    std::string each;
    const ast::Expr* each_list = nullptr;
    const ast::Expr* who = nullptr;
};

struct KnowledgeInfo {
    std::uint32_t symbol = 0;
    std::string source;                       // as written, relative to the declaring file's folder
    kb::Schema schema;                        // columns, k, ties, partition, features: defaults applied
    std::vector<const ast::Expr*> queries;    // aligned with schema.features
    const ast::Expr* weight = nullptr;        // over the local `distance`
    const ast::Expr* k = nullptr;             // a `k` that is no constant (then per query); null: schema.k
};

// An evaluator's shape (shape::EvaluatorShape) with what only the checker and the compiler see:
// the symbols, and the expressions of the governor's `assess:` that fill the `assessed` and
// `trait_threshold` fields, aligned with the shape's names; null only when no governor was given
// (outcomes_of).
using shape::AssessmentField;
using shape::NeighbourField;
using shape::PersonField;
using shape::ValuationField;

struct EvaluatorInfo {
    std::uint32_t governor = 0;                 // symbols
    std::uint32_t function = 0;
    shape::EvaluatorShape shape;
    std::vector<const ast::Expr*> assessed;
    std::vector<const ast::Expr*> trait_thresholds;
};

struct GovernorInfo {
    std::uint32_t symbol = 0;
    std::vector<ValueInfo> values;            // in the governor's check order
    std::uint32_t positive_threshold = 0;     // fn symbols: a trait → T_positive, T_negative
    std::uint32_t negative_threshold = 0;
    const ast::Expr* risk = nullptr;             // both null: a governor without risk
    const ast::Expr* risk_threshold = nullptr;
    const ast::Expr* rules_only = nullptr;       // the mode: when true, the rules alone decide; null: never
    const ast::Expr* tie_break = nullptr;        // over `recommended`, the behaviour executed; null: `prefer`, then order
    bool has_knowledge = false;                  // false: no `knowledge:`, so no expert opinion
    KnowledgeInfo knowledge;                     // when has_knowledge
    EvaluatorInfo evaluator;
    std::uint32_t explanations = 0;           // symbol of its explanations set
    std::vector<const ast::Expr*> templates;  // per member of the evaluator's outcome enum; null: none given
    std::vector<std::uint32_t> prefer;        // behaviour symbols, in order of preference
    std::vector<std::uint32_t> trace;         // definition symbols
};

}  // namespace ethos::check
