// JSON as ethos reads a request (`decide --input`, a `serve` line): nlohmann's parser, with what
// it lets through refused — a key given twice in one object (nlohmann keeps the last; which one a
// robot meant is unknowable), nesting deeper than a limit (its parser and copies recurse), and a
// number beyond the double range (which it reports only by an exception).
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ethos/result.hpp"

namespace ethos::detail {

// How deep a request may nest (`decide --input`); a server has its own (ServiceOptions).
inline constexpr std::size_t max_request_nesting = 512;

// Whether JSON text nests arrays and objects deeper than `limit` (brackets in strings do not count).
inline bool nested_deeper(std::string_view text, std::size_t limit) {
    std::size_t depth = 0;
    bool in_string = false, escaped = false;
    for (const char c : text) {
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > limit) return true;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return false;
}

struct StrictJsonError {
    enum class Kind { syntax, duplicate_key, too_deep } kind;
    std::string message;   // "not valid JSON: …", "blackboard: the key \"hour\" is given twice", …
};

// Parses `text` as `Json` (nlohmann::json or ordered_json); the Error's message is a sentence.
template <typename Json>
std::variant<Json, StrictJsonError> parse_strict(std::string_view text, std::size_t max_depth) {
    using Kind = StrictJsonError::Kind;
    if (nested_deeper(text, max_depth))
        return StrictJsonError{Kind::too_deep, fmt::format("the JSON nests arrays and objects more than {} deep, the limit", max_depth)};
    // The path to where the parser is, and the keys seen in each object open along it.
    struct Level {
        bool object = false;
        std::size_t index = 0;      // of the next element, in an array
        std::string key;            // the last key, in an object
        std::set<std::string> keys;
    };
    std::vector<Level> levels;
    std::optional<StrictJsonError> duplicate;
    auto path = [&] {
        std::string out;
        for (const Level& l : levels) {
            if (&l == &levels.back()) break;
            out += l.object ? (out.empty() ? "" : ".") + l.key : fmt::format("[{}]", l.index == 0 ? 0 : l.index - 1);
        }
        return out;
    };
    auto element = [&] {   // a value, object or array begins inside an array: it takes the next index
        if (!levels.empty() && !levels.back().object) ++levels.back().index;
    };
    const typename Json::parser_callback_t watch = [&](int, typename Json::parse_event_t event, Json& parsed) {
        using E = typename Json::parse_event_t;
        if (duplicate) return true;
        switch (event) {
            case E::object_start: element(); levels.push_back({true, 0, {}, {}}); break;
            case E::array_start: element(); levels.push_back({false, 0, {}, {}}); break;
            case E::object_end:
            case E::array_end:
                if (!levels.empty()) levels.pop_back();
                break;
            case E::key: {
                Level& l = levels.back();
                l.key = parsed.template get<std::string>();
                if (!l.keys.insert(l.key).second) {
                    const std::string where = path();
                    duplicate = StrictJsonError{Kind::duplicate_key, fmt::format("{}the key \"{}\" is given twice", where.empty() ? "" : where + ": ", l.key)};
                }
                break;
            }
            case E::value: element(); break;
        }
        return true;
    };
    try {
        Json j = Json::parse(text, watch);
        if (duplicate) return *duplicate;
        return j;
    } catch (const typename Json::exception& e) {   // nlohmann says where only through its exception
        std::string_view what = e.what();
        if (!what.empty() && what.front() == '[')
            if (const auto end = what.find("] "); end != std::string_view::npos) what.remove_prefix(end + 2);
        return StrictJsonError{Kind::syntax, fmt::format("not valid JSON: {}", what)};
    }
}

}  // namespace ethos::detail
