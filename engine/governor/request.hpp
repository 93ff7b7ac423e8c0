// One decision asked from outside, as JSON: the character, the candidates in the robot's order,
// and a value for every blackboard input of the policy.
//
//   {"character": "careful" | {"caution": 4, …}, "candidates": ["open_door", …], "blackboard": {…}}
//
// Enum values are written as a member's name or label, behaviours by name, records as objects
// with every field, optionals as null. Every mismatch is an Error naming the JSON path.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/governor/program.hpp"
#include "ethos/result.hpp"

namespace ethos::governor {

struct Request {
    std::vector<graph::Value> blackboard;   // aligned with governor::Program::inputs
    std::vector<std::uint32_t> candidates;  // behaviour indices
    std::vector<double> traits;             // aligned with governor::Program::traits
    std::string character;                  // its name, or "custom"
};

Result<Request> decode_request(const Program& program, const nlohmann::json& json,
                               const std::string& character_override);

// Why `behaviour`, proposed after the candidates `before`, cannot be one: it is one of them
// ("candidates[1]: `open_door` is already candidates[0]; …"). None when it is new.
std::optional<std::string> repeated_candidate(const Program& program, const std::vector<std::uint32_t>& before, std::uint32_t behaviour);

// The JSON Schema (2020-12) of what decode_request accepts for this program: the inputs with
// their types and declared ranges, enums as their members' names or labels, records as objects
// with every field, optionals as null, behaviours by name, characters by name or by traits.
nlohmann::ordered_json request_schema(const Program& program);

// Why `value` is outside the declared range of `t` ("99 is outside its range [0, 23]"), or none.
// `integer` is the value as written, when it is an integer.
std::optional<std::string> outside(const graph::InputType& t, double value, std::optional<std::int64_t> integer = std::nullopt);

// Why a value made at run time (a world's `decide(...)`) is outside what `t` declares — a number
// outside its range, at any depth of records and lists — as "blackboard.hour: 24 is outside its
// range [0, 23]", or none. Its type is the checker's business; only ranges are looked at here.
std::optional<std::string> outside_declared(const Program& p, const graph::InputType& t, const graph::Value& v,
                                            const std::string& path);

// Why a string is not a value of a `string` input: not strict UTF-8, or holding a NUL byte, as a
// policy file and a case file would not be (grammar/utf8.hpp). None when it is one.
std::optional<std::string> text_problem(std::string_view text);

// Why a number given for an `int` (a JSON number with a fraction or an exponent, or a double) is
// not one: not whole, outside the 64 bits of an int, or from ±2^53 on, where a double no longer
// holds every integer and the one written may have been rounded. None when it is one.
std::optional<std::string> integer_problem(double x);

// Why `value` is not a value of the trait: not a number, outside its range, or not whole for an
// int trait. Every character is checked by it: a request's, Policy::character's, Decider::decide's.
// For an enum trait, why `value` is not the index of one of its levels.
std::optional<std::string> trait_problem(const graph::TraitDesc& trait, double value);

// An enum trait's level named by a member's label or name (as an enum input reads one), or none.
std::optional<std::uint32_t> trait_level(const Program& program, const graph::TraitDesc& trait, const std::string& text);
// The levels of an enum trait as a user writes them: its labels, separated by commas.
std::string trait_levels_text(const graph::TraitDesc& trait);

// A character by name, or an Error listing the ones the policy has.
Result<std::vector<double>> character_traits(const Program& program, const std::string& name);

}  // namespace ethos::governor
