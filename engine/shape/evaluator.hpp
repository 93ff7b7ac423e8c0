// The shape of a governor's evaluator: a policy function from an `assessment` record of one
// candidate to a `verdict` record. The governor fills the assessment fields it knows by name, and
// the others from the expressions of its `assess:` property, and reads the verdict's. The checker
// resolves the shape once (check_evaluator in engine/checker/evaluator.cpp) and the governor's
// program keeps it, so the compiler and the governor never look a field up by its name. Below the
// checker and without the AST: the checker's EvaluatorInfo adds the expressions that fill the
// fields, which the compiler turns into nodes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ethos::shape {

// `assessed`: a field the governor's `assess:` gives an expression (EvaluatorShape::assessed).
// `trait_threshold`: a `threshold` field `assess:` gives from the character (EvaluatorShape::trait_thresholds).
// `neighbours`: the knowledge base's nearest cases, in the order retrieved (EvaluatorShape::neighbour).
enum class AssessmentField : std::uint8_t { rules, opinion, intention, values, risk, risk_threshold, assessed, trait_threshold, neighbours };
// `each`: a per-person value's utilities, one record per element of its list (PersonField), in
// the list's order; empty for a plain value.
enum class ValuationField : std::uint8_t { name, utility, positive, negative, each };
enum class PersonField : std::uint8_t { who, utility };
enum class NeighbourField : std::uint8_t { id, label, intention, distance, weight };

// Record and enum indices are the checked program's, which the governor's program keeps.
struct EvaluatorShape {
    std::uint32_t assessment_record = 0;        // records
    std::optional<std::uint32_t> valuation_record;
    std::vector<AssessmentField> assessment;    // per field of the assessment record
    std::vector<ValuationField> valuation;      // per field of the valuation record
    bool utility_optional = false;              // its `utility` is `number?`: an absent value is told `none`
    std::optional<std::uint32_t> person_record; // records: the element of the valuation's `each`
    std::vector<PersonField> person;            // per field of the person record
    bool person_utility_optional = false;       // the person record's `utility` is `number?`
    std::vector<std::string> assessed;          // the names of the `assessed` fields, in the record's order
    std::uint32_t verdict_record = 0;           // records: the evaluator's result
    std::uint32_t outcome_field = 0, desirability_field = 0;   // fields of the verdict record
    std::optional<std::uint32_t> branch_field, others_field;
    std::uint32_t outcome_enum = 0;             // enums: the explanations' keys
    std::optional<std::uint32_t> branch_enum;
    std::vector<std::string> trait_thresholds;  // the names of the `trait_threshold` fields, in the record's order
    std::optional<std::uint32_t> neighbour_record;   // records: the element of `neighbours`
    std::vector<NeighbourField> neighbour;           // per field of the neighbour record
    // The verdict's other fields, which the decision reports (indices into the verdict record,
    // in its order), and whether its desirability is a number (else an int).
    std::vector<std::uint32_t> verdict_fields;
    bool desirability_number = false;
};

}  // namespace ethos::shape
