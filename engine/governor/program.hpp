// The governor's program: the evaluation graph of one `governor` declaration with what the
// governor does with it — the rules, the stakeholder values and their thresholds, the knowledge
// base, the evaluator and its explanations, the characters. The compiler (engine/compiler/)
// writes it; the governor (governor.hpp) runs it, and the analyses read it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/graph/graph.hpp"
#include "engine/knowledge/schema.hpp"
#include "engine/shape/evaluator.hpp"
#include "engine/shape/lint_codes.hpp"

namespace ethos::governor {

using graph::no_node;
using graph::NodeId;

struct RuleDesc {
    std::int64_t id = 0;
    std::string text;
    NodeId when = no_node;                  // no_node: always
    bool require = false;                   // require: broken by every behaviour not listed
    std::vector<bool> listed;               // per behaviour
    Range range;
};

struct ValueDesc {
    std::string name;
    std::uint32_t trait = 0;
    NodeId utility = no_node;
    NodeId positive = no_node;              // T_positive of this value's trait
    NodeId negative = no_node;              // T_negative
    // A per-person value (`value v for p in people`): the list, once per candidate; the utility and
    // `who` are evaluated per element with it in `person_slot`. persons no_node: a plain value;
    // who no_node: the element names itself (a string, an enum member's label, a behaviour's name).
    NodeId persons = no_node;
    NodeId who = no_node;
    std::uint32_t person_slot = 0;
    bool per_person() const { return persons != no_node; }
};

struct KnowledgeDesc {
    std::string name;
    std::string source;                     // resolved against the policy file's folder
    std::optional<Range> source_range;      // the `source:` value that names it
    kb::Schema schema;
    Range range;                            // the declaration, for findings about the case base
    std::vector<NodeId> queries;            // aligned with schema.features
    NodeId weight = no_node;                // over the local `distance`
    std::uint32_t distance_slot = 0;
    NodeId k = no_node;                     // per candidate, when the policy's `k` is no constant (else schema.k)
};

struct ExplanationDesc {
    std::vector<NodeId> templates;          // per member of the evaluator's outcome enum
    // The locals a template reads.
    std::uint32_t action_slot = 0, desirability_slot = 0, rules_slot = 0, intentions_slot = 0, others_slot = 0,
                  cases_slot = 0, distances_slot = 0, no_case_slot = 0;
};

// One of the thresholds an evaluator compares with: a value's T_positive or T_negative, the
// risk threshold, or a `threshold` field of the assessment given by `assess:` from the character.
// The only way a character reaches a decision.
// Its number is graph::Program::thresholds at the same index.
struct ThresholdDesc {
    enum class Kind : std::uint8_t { positive, negative, risk, assessed } kind = Kind::positive;
    std::uint32_t value = 0;                // positive, negative: index into Program::values;
                                            // assessed: into EvaluatorShape::trait_thresholds
};

// The evaluator: a function of the policy from an assessment of one candidate to its verdict
// (its shape resolved by the checker; record and enum indices are the program's).
struct EvaluatorDesc {
    std::string name;
    NodeId verdict = no_node;               // the call, over the local `assessment_slot`
    std::uint32_t assessment_slot = 0;
    shape::EvaluatorShape shape;
    std::vector<NodeId> assessed;           // per `assessed` field of shape.assessment, in order: per candidate
    std::vector<ThresholdDesc> thresholds;  // 2i: T_positive of value i, 2i+1: T_negative; then the risk's
                                            // (when the governor has risk); then the trait-threshold fields'
    std::uint32_t first_trait_threshold = 0;   // the index of the first trait-threshold field's
    // The name a report gives a threshold: `T_positive(v)` for a value `v`, `risk_threshold`, or the field's.
    std::string threshold_name(std::uint32_t i, const std::vector<ValueDesc>& values) const {
        const ThresholdDesc& t = thresholds.at(i);
        switch (t.kind) {
            case ThresholdDesc::Kind::positive: return "T_positive(" + values[t.value].name + ")";
            case ThresholdDesc::Kind::negative: return "T_negative(" + values[t.value].name + ")";
            case ThresholdDesc::Kind::risk: return "risk_threshold";
            case ThresholdDesc::Kind::assessed: return shape.trait_thresholds[t.value];
        }
        return {};
    }
};

struct CharacterDesc {
    std::string name;
    std::string text;
    std::vector<double> traits;             // aligned with graph::Program::traits
    Range range;                            // the declaration
};

struct RecordedDesc {
    std::string name;
    NodeId node = no_node;
};

// One `governor` compiled: the graph and its types, and what the governor does with them.
struct Program : graph::Program {
    std::string name;
    std::vector<RuleDesc> rules;            // ascending id
    std::vector<ValueDesc> values;          // in the governor's check order
    NodeId risk = no_node;                  // both no_node: a governor without risk
    NodeId risk_threshold = no_node;
    NodeId rules_only = no_node;            // the mode: when it holds, the rules alone decide (no_node: never)
    Range rules_only_range;                 // its expression, for the decision's explanation
    NodeId tie_break = no_node;             // the stated tie-break over `recommended` (no_node: `prefer`, then order)
    Range tie_break_range;                  // its expression, for the decision's `tie_break`
    NodeId tie_break_draw = no_node;        // its first random draw (no_node: it draws nothing)
    std::uint32_t recommended_slot = 0;     // the local `recommended` it reads: list<behaviour>
    bool has_knowledge = false;             // false: no knowledge base, so no candidate has an expert opinion
    KnowledgeDesc knowledge;                // when has_knowledge
    EvaluatorDesc evaluator;
    ExplanationDesc explanations;
    std::vector<std::uint32_t> prefer;      // behaviours that win ties, in order of preference
    // The comparisons of two thresholds the evaluator can make (trait against trait): where each is
    // written. The analyses refuse a policy that has one: it is not axis-aligned.
    std::vector<Range> threshold_pairs;
    std::vector<CharacterDesc> characters;
    std::vector<RecordedDesc> recorded;     // per-candidate definitions the trace shows
    std::vector<shape::AllowInfo> allows;   // lint findings the program accepts (`ethos lint` applies them)

    const CharacterDesc* character(const std::string& n) const {
        for (const CharacterDesc& c : characters)
            if (c.name == n) return &c;
        return nullptr;
    }
};

}  // namespace ethos::governor
