// One decision asked from outside, as JSON: the character, the candidates in the robot's order,
// and a value for every blackboard input of the policy.
//
//   {"character": "arw" | {"wellbeing": 4, …}, "candidates": ["followup", …], "blackboard": {…}}
//
// Enum values are written as a member's name or label, behaviours by name, records as objects
// with every field, optionals as null. Every mismatch is an Error naming the JSON path.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/graph/graph.hpp"
#include "ethos/result.hpp"

namespace ethos::governor {

struct Request {
    std::vector<graph::Value> blackboard;   // aligned with GovernorProgram::inputs
    std::vector<std::uint32_t> candidates;  // behaviour indices
    std::vector<double> traits;             // aligned with GovernorProgram::traits
    std::string character;                  // its name, or "custom"
};

Result<Request> decode_request(const graph::GovernorProgram& program, const nlohmann::json& json,
                               const std::string& character_override);

// A character by name, or an Error listing the ones the policy has.
Result<std::vector<double>> character_traits(const graph::GovernorProgram& program, const std::string& name);

}  // namespace ethos::governor
