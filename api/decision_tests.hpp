// Decision tests (docs/testing.md): files of requests, each with the decision it must give, as a
// facility keeps them beside its scenario goldens. A `.decisions` file is JSON:
//
//   {"policy": "../policies/facility.policy",     (optional: the project's policy, or --policy)
//    "governor": "facility",                      (optional: when the policy has several)
//    "tests": [{"name": "…", "request": {…}, "expect": {"executed": "open_door", "/candidates/0/evaluation/branch": "bend"}}]}
//
// A request is what `ethos decide --input` reads (its "policy" key, which `ethos serve` reads, is
// dropped); an expectation names `executed` or `recommended`, or any field of the decision as
// `ethos decide --format json` writes it by a JSON pointer (RFC 6901), with the value it must have.
// `record` writes such a file from the lines of a decision log (`ethos serve --decision-log`).
// Problems are values with a code (E0932–E0937) and `file:line:col`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ethos/ethos.hpp"

namespace ethos::decision_tests {

inline constexpr std::string_view extension = ".decisions";

struct Problem {
    const char* code = "";
    std::string where;      // file:line:col, or the file (or flag) alone
    std::string message;
    std::string help;
};

struct Expectation {
    std::string field;                  // as written: "executed", or a pointer "/candidates/0/desirability"
    nlohmann::json::json_pointer pointer;
    nlohmann::json expected;
    std::uint32_t line = 0;             // of its key
};

struct Test {
    std::string name;
    nlohmann::json request;
    std::uint32_t line = 0;             // of the request
    std::vector<Expectation> expect;
};

struct File {
    std::string path;                               // as given
    std::optional<std::filesystem::path> policy;    // resolved against the file's folder
    std::string governor;                           // empty: the policy's only one
    std::vector<Test> tests;
};

// Reads a decision test file's text (`path` names it in problems).
std::variant<File, Problem> read(const std::string& path, std::string_view text);

// Decides the test's request with `decider` and compares. Nothing when it passes; else what
// failed, one line per expectation ("  FILE:LINE: FIELD: expected X, actual Y"). A request the
// policy refuses is a Problem (E0935).
std::variant<std::vector<std::string>, Problem> check(const File& file, const Test& test, Decider& decider);

// A decision test file from the lines of a decision log (docs/serve.md: one JSON object per line):
// every line, or only line `line` (1-based). Each test expects what the log says was decided:
// `executed` and `recommended`. Problems (E0937) name `LOG:LINE`.
std::variant<nlohmann::ordered_json, Problem> record(const std::string& log, std::string_view text, std::optional<std::size_t> line);

}  // namespace ethos::decision_tests
