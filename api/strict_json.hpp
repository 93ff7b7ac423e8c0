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
#include <utility>
#include <variant>
#include <vector>

#include "ethos/result.hpp"
#include "grammar/utf8.hpp"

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

// Where the first number written as `token` stands outside strings: its line and the column of
// its last byte, as nlohmann counts them for its parse errors. Its parser says where it stopped
// for every error but a number beyond the double range, which is this token.
inline std::pair<std::size_t, std::size_t> number_at(std::string_view text, std::string_view token) {
    const auto in_number = [](char c) { return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'; };
    std::size_t line = 1, line_start = 0;
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            line_start = i + 1;
        } else if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (in_number(c) && (i == 0 || !in_number(text[i - 1]))) {
            std::size_t end = i;
            while (end < text.size() && in_number(text[end])) ++end;
            if (text.substr(i, end - i) == token) return {line, end - line_start};
            i = end - 1;
        }
    }
    return {line, text.size() - line_start};   // not found: where the text ends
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
                    duplicate = StrictJsonError{Kind::duplicate_key, fmt::format("{}the key \"{}\" is given twice", where.empty() ? "" : cut_short(where) + ": ", cut_short(l.key))};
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
        // out_of_range.406, "number overflow parsing '1e400'", says what but not where.
        constexpr std::string_view overflow = "number overflow parsing '";
        if (e.id == 406 && what.starts_with(overflow) && what.ends_with('\'')) {
            const std::string_view token = what.substr(overflow.size(), what.size() - overflow.size() - 1);
            const auto [line, column] = number_at(text, token);
            return StrictJsonError{Kind::syntax, fmt::format("not valid JSON: parse error at line {}, column {}: number overflow parsing '{}' "
                                                             "(beyond the range of a double)", line, column, cut_short(token))};
        }
        return StrictJsonError{Kind::syntax, fmt::format("not valid JSON: {}", cut_short(what, 4 * max_shown_bytes))};
    }
}

}  // namespace ethos::detail
