// The conversions of case-file cells that more than one feature kind shares.
#include "engine/knowledge/cell.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace ethos::kb {

std::string quote_text(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string spelled(const Cell& c) {
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return "null";
    case Cell::Tag::integer:
    case Cell::Tag::unsigned_integer:
    case Cell::Tag::number:
        return c.text;
    case Cell::Tag::text:
        return quote_text(c.text);
    case Cell::Tag::raw:
        return c.text.empty() ? "an empty cell" : quote_text(c.text);
    case Cell::Tag::boolean:
        return c.number != 0 ? "true" : "false";
    case Cell::Tag::array:
        return "an array";
    case Cell::Tag::object:
        return "an object";
    }
    return "?";
}

Value Value::of_set(std::vector<std::string> xs) {
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    Value v;
    v.tag = Tag::set;
    v.items = std::move(xs);
    return v;
}

Result<std::vector<std::string>> string_array(std::string_view json) {
    const nlohmann::json parsed = nlohmann::json::parse(json, nullptr, false);
    if (!parsed.is_array())
        return Error{fmt::format("expected a set, a JSON array of strings such as [\"a\", \"b\"], not {}", quote_text(json))};
    std::vector<std::string> out;
    out.reserve(parsed.size());
    for (std::size_t i = 0; i < parsed.size(); ++i) {
        if (!parsed[i].is_string())
            return Error{fmt::format("element {} of the set is not a string: {}", i + 1, parsed[i].dump())};
        out.push_back(parsed[i].get<std::string>());
    }
    return out;
}

Parsed parse_double(std::string_view s, double& out) {
    if (s.empty()) return Parsed::not_a_number;
    const char* first = s.data();
    const char* last = s.data() + s.size();
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ptr != last) return Parsed::not_a_number;
    if (ec == std::errc::result_out_of_range) {
        // Overflow or underflow: long double has the range to tell them apart.
        long double wide = 0.0L;
        const auto [p2, ec2] = std::from_chars(first, last, wide);
        if (ec2 != std::errc{} || p2 != last) return Parsed::not_finite;
        value = static_cast<double>(wide);
    } else if (ec != std::errc{}) {
        return Parsed::not_a_number;
    }
    if (!std::isfinite(value)) return Parsed::not_finite;
    out = value;
    return Parsed::ok;
}

Result<std::optional<double>> cell_number(const Cell& c) {
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return std::optional<double>{};
    case Cell::Tag::integer:
        return std::optional<double>{static_cast<double>(c.integer)};
    case Cell::Tag::unsigned_integer:
        return std::optional<double>{static_cast<double>(c.unsigned_integer)};
    case Cell::Tag::number:
        if (!std::isfinite(c.number)) return Error{"the value is not finite: " + c.text};
        return std::optional<double>{c.number};
    case Cell::Tag::raw: {
        if (c.text.empty()) return std::optional<double>{};
        double x = 0.0;
        switch (parse_double(c.text, x)) {
        case Parsed::ok:
            return std::optional<double>{x};
        case Parsed::not_finite:
            return Error{"the value is not finite: " + c.text};
        case Parsed::not_a_number:
            break;
        }
        return Error{"expected a number, not " + spelled(c)};
    }
    case Cell::Tag::text:
    case Cell::Tag::boolean:
    case Cell::Tag::array:
    case Cell::Tag::object:
        break;
    }
    return Error{"expected a number, not " + spelled(c)};
}

}  // namespace ethos::kb
