// The built-in functions of the policy language, one entry each: the name, the parameters, how the
// checker types a call, how it is evaluated, what the trait analysis may assume of it and its line
// of documentation. The checker, the compiler, the evaluator, the analysis and docs/language.md
// all read this one table, so that a built-in cannot be known to one and missing in another.
// Adding a built-in is one entry in registry.cpp.
//
// This header names no type above the checker: evaluation is a plain function pointer over a
// `Call` (call.hpp), which only the evaluator and registry.cpp see.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace ethos::graph {
struct Value;
}

namespace ethos::builtins {

class Call;
using Evaluate = graph::Value (*)(Call&);

// How the arguments are given.
enum class Arity : std::uint8_t {
    positional,    // exactly the parameters, in order, unlabelled
    two_or_more,   // two or more unlabelled arguments, each as the first parameter (min, max)
    named,         // by label or position; the first `required` must be given, the rest have defaults
};

// How the checker types a call. The four `numbers_*` rules are generic: each argument is a number
// (int or number) named in a diagnostic by its parameter's `what`. The others are one built-in's
// (or one family's) own rule, spelled out in the checker.
enum class Typing : std::uint8_t {
    numbers_to_number,    // the result is a number
    numbers_to_int,       // the result is an int
    numbers_to_bool,      // the result is a bool
    numbers_keep_kind,    // the result is an int when every argument is one, else a number
    rounding,             // round(x, digits, mode)
    enum_code,            // code(e)
    enum_text,            // label(e), name(b)
    enum_parse,           // parse(E, s) -> E?: the first argument names an enum
    length,               // len(list or string)
    membership,           // contains(list, x)
    first_element,        // first(list) -> T?
    list_text,            // pylist(list)
    joined,               // join(list, separator)
    appended,             // append(list, x) -> list
    int_range,            // range(n) -> list<int>
    string_test,          // starts_with(s, prefix), ends_with(s, suffix) -> bool
    string_split,         // split(s, separator) -> list<string>
    failure,              // fail(message): never yields
    distribution,         // gamma, normal, beta
    discretise,           // discretise(d, from:, to:, width:, by:)
    interpolation,        // a string with `{…}` parts; not called by name
    random_range,         // randrange(stop) or randrange(start, stop[, step]): ints -> int
    list_choice,          // choice(list<T>) -> T
    list_shuffle,         // shuffle(list<T>) -> list<T>
};

// What the trait analysis (analysis/trait_use.cpp) may assume when a trait reaches an argument.
enum class Monotone : std::uint8_t {
    opaque,                          // nothing
    in_first,                        // non-decreasing in its only argument
    in_first_when_rest_trait_free,   // non-decreasing in the first argument while the others do not vary
    in_every,                        // non-decreasing in every argument
};

struct Param {
    std::string_view name;
    std::string_view what = {};        // how a diagnostic names this argument ("the base of `pow`")
    bool keyword = false;              // a bare name read when compiling (a rounding mode), not a value
    std::optional<double> fallback = {};   // the value of a named argument left out
};

inline constexpr std::size_t max_params = 5;

struct Builtin {
    std::string_view name;
    Param params[max_params] = {};
    Arity arity = Arity::positional;
    std::uint8_t required = 0;         // Arity::named: how many of the first parameters must be given
    Typing typing = Typing::numbers_to_number;
    Evaluate evaluate = nullptr;
    // The built-in on one number as a plain function, when `evaluate` is exactly it wherever its
    // result is a finite number: a reduction over a distribution may then run it in a loop of
    // doubles (graph/kernel.hpp), which leaves any other result to `evaluate` and its fault.
    double (*scalar)(double) = nullptr;
    Monotone monotone = Monotone::opaque;
    std::string_view signature;        // as the documentation shows it, overloads separated by " | "
    std::string_view doc;              // one line: what it gives, and when it is a fault
    bool callable = true;              // false: an operation of the language that has no name to call
    // The standard module a caller must import for the name to be in scope ("std.compat.python");
    // empty: always in scope.
    std::string_view module = {};
    // Draws from the run's random generator (Call::random): never folded, and callable only in a
    // world's handlers and initial values, never where the governor could reach it (a `fn`).
    bool draws = false;

    std::size_t param_count() const {
        std::size_t n = 0;
        while (n < max_params && !params[n].name.empty()) ++n;
        return n;
    }
};

// Every entry, in the order of the table; an entry's index is what a graph node keeps.
std::span<const Builtin> all();
const Builtin& at(std::uint32_t index);
// The built-in called `name`, if any (never the uncallable ones).
std::optional<std::uint32_t> find(std::string_view name);
// The operation behind string interpolation.
std::uint32_t interpolation();

// The section of docs/language.md between its markers, generated from the table (docs.cpp).
std::string reference_section();
inline constexpr std::string_view reference_begin = "<!-- built-ins: generated from engine/builtins/registry.cpp -->\n";
inline constexpr std::string_view reference_end = "<!-- end of built-ins -->\n";

}  // namespace ethos::builtins
