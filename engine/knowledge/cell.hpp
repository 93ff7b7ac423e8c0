// The cells of a case base: a Value as a case or a query keeps it, and a Cell as a reader found
// it in the file, with the conversions that more than one feature kind shares.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ethos/result.hpp"

namespace ethos::kb {

// One cell of a case or of a query.
// A set (a set-valued feature's cell or query) holds its elements sorted and distinct.
struct Value {
    enum class Tag { missing, text, number, set } tag = Tag::missing;
    std::string text;
    double number = 0.0;
    std::vector<std::string> items;   // set: sorted, distinct

    static Value missing() { return {}; }
    static Value of(std::string s) { return {Tag::text, std::move(s), 0.0, {}}; }
    static Value of(double x) { return {Tag::number, {}, x, {}}; }
    static Value of_set(std::vector<std::string> xs);   // sorts and removes duplicates
};

// Where a cell is in its file; column 0 when only the line is known.
struct Pos {
    std::uint32_t line = 0;
    std::uint32_t column = 0;   // 1-based, in bytes
};

// One cell before it is checked against its column. JSON cells carry their JSON type; a CSV
// cell is `raw` text (or null when empty), interpreted by its column.
struct Cell {
    enum class Tag { absent, null, integer, unsigned_integer, number, text, raw, boolean, array, object };
    Tag tag = Tag::absent;
    std::int64_t integer = 0;
    std::uint64_t unsigned_integer = 0;
    double number = 0.0;   // number; boolean as 0/1
    std::string text;      // text and raw; the literal of a JSON number
    Pos pos;               // of the value (CSV: the field; JSON: the value after its key)
};

// `text` in double quotes, with `"`, `\` and line breaks escaped.
std::string quote_text(std::string_view text);

// How a cell is named in a message: `null`, `an empty cell`, `"text"`, `1.5`, `true`, `an array`.
std::string spelled(const Cell& c);

enum class Parsed { ok, not_a_number, not_finite };

// The whole of `s` as a decimal number (std::from_chars: no leading '+' or spaces).
Parsed parse_double(std::string_view s, double& out);

// The text of a JSON array of strings (a set-valued cell: as the JSON reader hands it over, or a
// CSV cell written the same way, `["living"]`) as its elements, in order; an Error saying what is
// wrong (without the place) when it is not one.
Result<std::vector<std::string>> string_array(std::string_view json);

// A cell as a number, for numeric columns: empty when it is null; an Error saying what is wrong
// (without the place, which the loader adds) when it is not a finite number.
Result<std::optional<double>> cell_number(const Cell& c);

}  // namespace ethos::kb
