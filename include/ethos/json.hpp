// JSON at the edge of ethos, kept apart so that ethos/ethos.hpp exposes no third-party type.
//
// A request, as `ethos decide` reads it (docs/api.md):
//   {"character": "arw" | {"wellbeing": 4, …}, "candidates": ["followup", …], "blackboard": {…}}
// Enum values are a member's name or label, behaviours by name, records objects with every
// field, optionals null. Every mismatch is an Error naming the JSON path (`blackboard.missed`).
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "ethos/ethos.hpp"

namespace ethos {

struct Request {
    Blackboard blackboard;
    std::vector<Behaviour> candidates;   // in the robot's order
    Character character;
};

// `character` (a name), when not empty, replaces the request's character.
Result<Request> read_request(const Policy& policy, const nlohmann::json& request, std::string_view character = {});
// The same from text; a syntax error names its line and column.
Result<Request> parse_request(const Policy& policy, std::string_view text, std::string_view character = {});

// The JSON Schema (2020-12) of what read_request accepts for this policy (docs/serve.md): its
// inputs with their types and declared ranges, enums as member names or labels, records as
// objects with every field, optionals as null, characters by name or by trait values.
nlohmann::ordered_json request_schema(const Policy& policy);

// The decision with every candidate's report and explanation, in the field names of `ethos decide
// --format json`.
nlohmann::ordered_json to_json(const Decision& decision);

// Problems as `--error-format json` prints them: an array of {code, severity, file, line, column,
// end_line, end_column, message, help?, notes?}, as text (a file name need not be UTF-8).
std::string problems_json(const std::vector<Problem>& problems);

}  // namespace ethos
