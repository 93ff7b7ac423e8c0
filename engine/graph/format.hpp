// The one printer of run-time values: how the language shows a value in a string (concatenation,
// join, pylist), and how the renderers show one to a reader. Both are the same walk of the value;
// they differ only in where strings are quoted and whether names pass through a cleaner.
#pragma once

#include <string>
#include <string_view>

#include "engine/graph/value.hpp"

namespace ethos::graph {

struct Program;

// Python's repr of a double: the shortest round-trip digits, with ".0" when integral; "nan",
// "inf", "-inf", "-0.0"; an exponent ("1e-05", "1e+16") outside [1e-4, 1e16).
std::string python_repr(double x);

// How the language shows a value in a string: "1", "1.0", "true", an enum's label, a behaviour's
// name, a string as it is, a list as Python's repr ("['safety', 2]"), a record as "(1, a)".
std::string language_text(const Value& v, const Program& program);
// Python's repr of a list, as `pylist` makes it: its strings in single quotes.
std::string python_list(const Value& list, const Program& program);

// A value shown to a reader: as language_text, but every string in single quotes, and every
// string and name passed through `clean` (a renderer keeps them on one line). An enum or a
// behaviour that the program does not have shows as "enum E.M" or "#B" rather than failing.
using TextCleaner = std::string (*)(std::string_view);
std::string display_text(const Value& v, const Program& program, TextCleaner clean);

}  // namespace ethos::graph
