// Python compatibility: the arithmetic that exists only to reproduce the authors' Python reference
// implementation bit for bit, and that no other policy needs. A policy opts in with
// `import std.compat.python;` (stdlib/compat/python.policy); the knowledge base calls this room
// only for a knowledge block that did.
//
// What lives here, and what does not. Here: pandas' imprecise reading of JSON decimals
// (`pandas_floats: true`). Not here, because they define a language feature rather than emulate
// Python: the number spelling `python_repr` (graph/format.cpp) is the language's default text of
// a number for every policy; the Yeo-Johnson, standardisation and min-max fitting arithmetic
// (knowledge/fit.cpp) is the definition of those transforms; the rounding modes, numpy's
// `half_even_scaled` among them (numerics/rounding.cpp), are modes any policy may name; and
// `pylist`'s list text (graph/format.cpp) needs the graph's values, which lie above this room.
//
// This room is below the knowledge base: it includes nothing of the engine.
#pragma once

#include <optional>
#include <string_view>

namespace ethos::compat::python {

// The standard module whose import opts a module in (stdlib/compat/python.policy): the built-ins
// and knowledge properties that emulate Python are legal only in a module importing it.
inline constexpr std::string_view module = "std.compat.python";

// pandas `read_json(precise_float=False)` (ujson) reading a JSON number literal: I + F·10⁻ⁿ in
// doubles with at most 15 fraction digits, the sign applied last, an exponent as pow(10, e)
// (SPEC §7.2). Empty if `literal` is not a JSON number.
std::optional<double> pandas_imprecise_double(std::string_view literal);

}  // namespace ethos::compat::python
