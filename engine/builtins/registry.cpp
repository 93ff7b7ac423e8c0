// The table of built-in functions (registry.hpp), and how each is evaluated. The checker has
// already typed every call, so an evaluation reads its arguments without checking their kinds.
#include "engine/builtins/registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>

#include "engine/builtins/call.hpp"
#include "engine/compat/python.hpp"
#include "engine/numerics/python_random.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::builtins {
namespace {

using graph::Kind;
using graph::Value;

bool all_int(const Call& c) {
    return std::all_of(c.args.begin(), c.args.end(), [](const Value& v) { return v.kind == Kind::integer; });
}

// ------------------------------------------------ numbers

Value abs_of(Call& c) {
    const Value& x = c.args[0];
    if (x.kind == Kind::integer) {
        if (x.integer == INT64_MIN) return c.fail("integer overflow: abs(-9223372036854775808) does not fit in an int");
        return Value::of_int(x.integer < 0 ? -x.integer : x.integer);
    }
    return c.number(std::fabs(x.number));
}

Value exp_of(Call& c) { return c.number(std::exp(c.args[0].as_double())); }

Value log_of(Call& c) {
    if (c.args[0].as_double() <= 0) return c.fail("log of a number that is not positive");
    return c.number(std::log(c.args[0].as_double()));
}

Value log1p_of(Call& c) {
    if (c.args[0].as_double() <= -1) return c.fail("log1p of a number not above -1");
    return c.number(std::log1p(c.args[0].as_double()));
}

Value sqrt_of(Call& c) {
    if (c.args[0].as_double() < 0) return c.fail("square root of a negative number");
    return c.number(std::sqrt(c.args[0].as_double()));
}

Value pow_of(Call& c) { return c.number(std::pow(c.args[0].as_double(), c.args[1].as_double())); }

// The first of the largest (or smallest), ordered exactly across ints and numbers. A mixed
// int/number result is a number, as the checker typed it.
template <bool largest>
Value extreme(Call& c) {
    Value best = c.args[0];
    for (std::size_t i = 1; i < c.args.size(); ++i) {
        const std::partial_ordering order = graph::compare_numbers(c.args[i], best);
        if (largest ? order > 0 : order < 0) best = c.args[i];
    }
    return all_int(c) ? best : Value::of_number(best.as_double());
}

// x held within [lo, hi], compared exactly as `<` compares; bounds the wrong way round, or a NaN
// (which no bound orders), are a fault rather than a silent pick of one bound.
Value clamp_of(Call& c) {
    const Value &x = c.args[0], &lo = c.args[1], &hi = c.args[2];
    const std::partial_ordering bounds = graph::compare_numbers(lo, hi);
    if (bounds == std::partial_ordering::unordered || graph::compare_numbers(x, lo) == std::partial_ordering::unordered)
        return c.fail("`clamp` of a value that is not a number (nan)");
    if (bounds > 0)
        return c.fail(fmt::format("`clamp` needs lo <= hi, but lo is {} and hi is {}", c.to_text(lo), c.to_text(hi)));
    const Value& held = graph::compare_numbers(x, lo) < 0 ? lo : graph::compare_numbers(x, hi) > 0 ? hi : x;
    return all_int(c) ? held : Value::of_number(held.as_double());
}

template <bool down>
Value whole(Call& c) {
    const Value& x = c.args[0];
    if (x.kind == Kind::integer) return x;   // already whole: through a double it could round
    const double w = down ? std::floor(x.number) : std::ceil(x.number);
    if (!(w >= -9223372036854775808.0 && w < 9223372036854775808.0)) return c.fail("the value does not fit in an int");
    return Value::of_int(static_cast<std::int64_t>(w));
}

Value round_of(Call& c) {
    const auto mode = num::rounding_from_name(c.text);
    // Beyond ±400 places every double rounds as at ±400 (round_to), so the clamp loses nothing
    // and an absurd count cannot wrap around in the conversion to int.
    const auto digits = static_cast<int>(std::clamp<std::int64_t>(c.args[1].integer, -400, 400));
    return c.number(num::round_to(c.args[0].as_double(), digits, *mode));
}

Value is_nan_of(Call& c) { return Value::of_bool(std::isnan(c.args[0].as_double())); }

// ------------------------------------------------ enums, behaviours, lists and strings

Value code_of(Call& c) {
    const Value& e = c.args[0];
    return Value::of_int(c.program().enums[e.ref].codes[e.member]);
}

Value label_of(Call& c) {
    const Value& e = c.args[0];
    if (e.kind == Kind::behaviour) return Value::of_string(c.program().behaviours[e.ref]);
    return Value::of_string(c.program().enums[e.ref].labels[e.member]);
}

// parse(E, s): args[0] is the enum's index (the compiler's constant), args[1] the label.
Value parse_of(Call& c) {
    const graph::EnumDesc& e = c.program().enums[static_cast<std::size_t>(c.args[0].integer)];
    for (std::size_t m = 0; m < e.labels.size(); ++m)
        if (e.labels[m] == c.args[1].text) return Value::of_enum(static_cast<std::uint32_t>(c.args[0].integer), static_cast<std::uint32_t>(m));
    return Value::none();
}

Value name_of(Call& c) {
    const Value& e = c.args[0];
    if (e.kind == Kind::behaviour) return Value::of_string(c.program().behaviours[e.ref]);
    return Value::of_string(c.program().enums[e.ref].members[e.member]);
}

Value len_of(Call& c) {
    const Value& x = c.args[0];
    if (x.kind == Kind::string) return Value::of_int(static_cast<std::int64_t>(x.text.size()));
    return Value::of_int(static_cast<std::int64_t>(x.items->size()));
}

Value contains_of(Call& c) {
    const auto& items = *c.args[0].items;
    return Value::of_bool(std::any_of(items.begin(), items.end(), [&](const Value& x) { return graph::equal(x, c.args[1]); }));
}

Value first_of(Call& c) { return c.args[0].items->empty() ? Value::none() : c.args[0].items->front(); }

Value text(Call& c, std::string out) {
    if (!c.string_fits(out.size())) return Value::none();
    return Value::of_string(std::move(out));
}

Value pylist_of(Call& c) { return text(c, c.pylist(c.args[0])); }

Value join_of(Call& c) {
    std::string out;
    const auto& items = *c.args[0].items;
    for (std::size_t i = 0; i < items.size(); ++i) {
        if (i) out += c.args[1].text;
        out += c.to_text(items[i]);
        if (out.size() > max_string_bytes) break;   // refused by text(), before it grows further
    }
    return text(c, std::move(out));
}

// ------------------------------------------------ lists and strings a world builds

Value append_of(Call& c) {
    const auto& items = *c.args[0].items;
    graph::ListPool::Items out = c.new_list(items.size() + 1);
    if (!out) return Value::none();
    out->assign(items.begin(), items.end());
    out->push_back(c.args[1]);
    return Value::of_items(std::move(out));
}

Value range_of(Call& c) {
    const std::int64_t n = c.args[0].integer;
    if (n < 0) return c.fail(fmt::format("`range` of a negative count ({})", n));
    graph::ListPool::Items out = c.new_list(static_cast<std::uint64_t>(n));
    if (!out) return Value::none();
    out->reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) out->push_back(Value::of_int(i));
    return Value::of_items(std::move(out));
}

Value starts_with_of(Call& c) { return Value::of_bool(std::string_view(c.args[0].text).starts_with(c.args[1].text)); }
Value ends_with_of(Call& c) { return Value::of_bool(std::string_view(c.args[0].text).ends_with(c.args[1].text)); }

// As Python's str.split(sep): the pieces between the separators, empty ones kept.
Value split_of(Call& c) {
    const std::string_view s = c.args[0].text, sep = c.args[1].text;
    if (sep.empty()) return c.fail("`split` by an empty separator");
    std::size_t pieces = 1;
    for (std::size_t at = s.find(sep); at != std::string_view::npos; at = s.find(sep, at + sep.size())) ++pieces;
    graph::ListPool::Items out = c.new_list(pieces + s.size() / string_bytes_per_operation);
    if (!out) return Value::none();
    out->reserve(pieces);
    std::size_t from = 0;
    for (std::size_t at = s.find(sep); at != std::string_view::npos; at = s.find(sep, from)) {
        out->push_back(Value::of_string(std::string(s.substr(from, at - from))));
        from = at + sep.size();
    }
    out->push_back(Value::of_string(std::string(s.substr(from))));
    return Value::of_items(std::move(out));
}

// A lookup that must not fall through stops the evaluation here, with the policy's own words.
Value fail_of(Call& c) { return c.fail(c.args[0].text); }

Value interpolate(Call& c) {
    std::string out;
    for (const Value& part : c.args) {
        out += c.to_text(part);
        if (out.size() > max_string_bytes) break;   // refused by text(), before it grows further
    }
    return text(c, std::move(out));
}

// ------------------------------------------------ distributions

template <num::Family family>
Value continuous(Call& c) {
    Value v;
    v.kind = Kind::continuous;
    v.continuous.family = family;
    for (std::size_t i = 0; i < c.args.size() && i < 4; ++i)
        if (c.args[i].kind != Kind::none) v.continuous.p[i] = c.args[i].as_double();
    return v;
}

Value discretise_of(Call& c) {
    const num::BinSpec spec{c.args[1].as_double(), c.args[2].as_double(), c.args[3].as_double(), c.text != "density"};
    const num::Continuous& d = c.args[0].continuous;
    const BinsKey key{static_cast<double>(d.family), d.p[0], d.p[1], d.p[2], d.p[3], spec.from, spec.to, spec.width, spec.by_mass ? 1.0 : 0.0};
    Value v;
    v.kind = Kind::dist;
    BinsCache& cache = c.bins_cache();
    if (auto it = cache.find(key); it != cache.end()) {
        v.bins = it->second;
        return v;
    }
    auto bins = num::discretise(d, spec);
    if (!bins) return c.fail(bins.error().message);
    for (double m : bins->mass)
        if (!std::isfinite(m)) return c.fail("the distribution has a mass that is not a finite number");
    v.bins = std::make_shared<const num::Bins>(std::move(bins).value());
    if (cache.size() >= bins_cache_limit) cache.clear();
    cache.emplace(key, v.bins);
    return v;
}

// ------------------------------------------------ random draws (CPython's random module)

// The run's generator, or null after a fault saying why there is none.
num::PythonRandom* generator(Call& c, std::string_view name) {
    num::PythonRandom* r = c.random();
    if (!r)
        c.fail(fmt::format("`{}` draws from the run's random generator, but this run has no seed: give the scenario "
                           "`seed <int>;` or run with `--seed <int>`", name));
    return r;
}

Value random_of(Call& c) {
    num::PythonRandom* r = generator(c, "random");
    return r ? Value::of_number(r->random()) : Value::none();
}

Value randrange_of(Call& c) {
    num::PythonRandom* r = generator(c, "randrange");
    if (!r) return Value::none();
    const std::size_t n = c.args.size();
    const auto d = n == 1 ? r->randrange(c.args[0].integer)
                          : r->randrange(c.args[0].integer, c.args[1].integer, n == 3 ? c.args[2].integer : 1);
    std::string call = "randrange(";
    for (std::size_t i = 0; i < n; ++i) call += (i ? ", " : "") + std::to_string(c.args[i].integer);
    call += ')';
    if (d.error == num::PythonRandom::RangeError::zero_step) return c.fail(fmt::format("`{}` has a step of 0", call));
    if (d.error == num::PythonRandom::RangeError::empty)
        return c.fail(fmt::format("`{}` is an empty range: it holds no int to draw", call));
    return Value::of_int(d.value);
}

Value choice_of(Call& c) {
    num::PythonRandom* r = generator(c, "choice");
    if (!r) return Value::none();
    const auto& items = *c.args[0].items;
    if (items.empty()) return c.fail("`choice` of an empty list: there is nothing to choose from");
    return items[static_cast<std::size_t>(r->randbelow(items.size()))];
}

Value shuffle_of(Call& c) {
    num::PythonRandom* r = generator(c, "shuffle");
    if (!r) return Value::none();
    std::vector<Value> items = *c.args[0].items;
    r->shuffle(items);
    return Value::of_list(std::move(items), c.args[0].kind);
}

// ------------------------------------------------ the table

constexpr Builtin table[] = {
    {.name = "abs", .params = {{"x", "the argument of `abs`"}}, .typing = Typing::numbers_keep_kind, .evaluate = abs_of, .scalar = [](double x) { return std::fabs(x); },
     .signature = "abs(x: int) -> int | abs(x: number) -> number",
     .doc = "the absolute value; of the smallest int, a fault (it has no positive int)"},
    {.name = "exp", .params = {{"x", "the argument of `exp`"}}, .typing = Typing::numbers_to_number, .evaluate = exp_of, .scalar = [](double x) { return std::exp(x); },
     .monotone = Monotone::in_first, .signature = "exp(x: number) -> number", .doc = "e to the power x; a fault when that is not a finite number"},
    {.name = "log", .params = {{"x", "the argument of `log`"}}, .typing = Typing::numbers_to_number, .evaluate = log_of, .scalar = [](double x) { return std::log(x); },
     .monotone = Monotone::in_first, .signature = "log(x: number) -> number", .doc = "the natural logarithm; a fault when x <= 0"},
    {.name = "log1p", .params = {{"x", "the argument of `log1p`"}}, .typing = Typing::numbers_to_number, .evaluate = log1p_of, .scalar = [](double x) { return std::log1p(x); },
     .monotone = Monotone::in_first, .signature = "log1p(x: number) -> number",
     .doc = "log(1 + x), accurate for small x; a fault when x <= -1"},
    {.name = "sqrt", .params = {{"x", "the argument of `sqrt`"}}, .typing = Typing::numbers_to_number, .evaluate = sqrt_of, .scalar = [](double x) { return std::sqrt(x); },
     .monotone = Monotone::in_first, .signature = "sqrt(x: number) -> number", .doc = "the square root; a fault when x < 0"},
    {.name = "pow", .params = {{"base", "the base of `pow`"}, {"exponent", "the exponent of `pow`"}}, .typing = Typing::numbers_to_number,
     .evaluate = pow_of, .signature = "pow(base: number, exponent: number) -> number",
     .doc = "base to the power exponent; a fault when that is not a finite number"},
    {.name = "min", .params = {{"x", "an argument of `min`"}}, .arity = Arity::two_or_more, .typing = Typing::numbers_keep_kind,
     .evaluate = extreme<false>, .monotone = Monotone::in_every, .signature = "min(x: int, …) -> int | min(x: number, …) -> number",
     .doc = "the smallest of two or more arguments, the first of equals, ordered exactly across ints and numbers"},
    {.name = "max", .params = {{"x", "an argument of `max`"}}, .arity = Arity::two_or_more, .typing = Typing::numbers_keep_kind,
     .evaluate = extreme<true>, .monotone = Monotone::in_every, .signature = "max(x: int, …) -> int | max(x: number, …) -> number",
     .doc = "the largest of two or more arguments, the first of equals, ordered exactly across ints and numbers"},
    {.name = "floor", .params = {{"x", "the argument of `floor`"}}, .typing = Typing::numbers_to_int, .evaluate = whole<true>,
     .monotone = Monotone::in_first, .signature = "floor(x: number) -> int",
     .doc = "the largest int not above x (an int is itself); a fault when it does not fit in an int"},
    {.name = "ceil", .params = {{"x", "the argument of `ceil`"}}, .typing = Typing::numbers_to_int, .evaluate = whole<false>,
     .monotone = Monotone::in_first, .signature = "ceil(x: number) -> int",
     .doc = "the smallest int not below x (an int is itself); a fault when it does not fit in an int"},
    {.name = "round", .params = {{"x", "the value to round"}, {"digits", "the number of digits"}, {"mode", "the rounding mode", true}},
     .typing = Typing::rounding, .evaluate = round_of, .monotone = Monotone::in_first_when_rest_trait_free,
     .signature = "round(x: number, digits: int, mode) -> number", .doc = "x rounded to `digits` decimal places by a rounding mode (below)"},
    {.name = "code", .params = {{"e"}}, .typing = Typing::enum_code, .evaluate = code_of, .signature = "code(e: enum) -> int",
     .doc = "the code of an enum member"},
    {.name = "label", .params = {{"e"}}, .typing = Typing::enum_text, .evaluate = label_of,
     .signature = "label(e: enum or behaviour) -> string", .doc = "the label of an enum member, or a behaviour's name"},
    {.name = "name", .params = {{"b"}}, .typing = Typing::enum_text, .evaluate = name_of,
     .signature = "name(b: behaviour or enum) -> string", .doc = "the name of a behaviour, or of an enum member as declared"},
    {.name = "parse", .params = {{"E"}, {"label", "the label to parse"}}, .typing = Typing::enum_parse, .evaluate = parse_of,
     .signature = "parse(E: an enum's name, label: string) -> E?",
     .doc = "the member of enum E whose label (as `label` gives it) is the string, byte for byte; `none` when no member has it"},
    {.name = "len", .params = {{"list"}}, .typing = Typing::length, .evaluate = len_of, .signature = "len(list: list<T> or string) -> int",
     .doc = "the number of elements of a list, or of bytes of a string"},
    {.name = "contains", .params = {{"list"}, {"x"}}, .typing = Typing::membership, .evaluate = contains_of,
     .signature = "contains(list: list<T>, x: T) -> bool", .doc = "whether an element of the list equals x"},
    {.name = "first", .params = {{"list"}}, .typing = Typing::first_element, .evaluate = first_of, .signature = "first(list: list<T>) -> T?",
     .doc = "the first element, or `none` for an empty list"},
    {.name = "is_nan", .params = {{"x", "the argument of `is_nan`"}}, .typing = Typing::numbers_to_bool, .evaluate = is_nan_of,
     .signature = "is_nan(x: number) -> bool", .doc = "whether x is not a number (nan)"},
    {.name = "pylist", .params = {{"list"}}, .typing = Typing::list_text, .evaluate = pylist_of, .signature = "pylist(list: list<T>) -> string",
     .doc = "the list rendered as Python prints it, `['safety']`", .module = compat::python::module},
    {.name = "join", .params = {{"list"}, {"separator", "the separator"}}, .typing = Typing::joined, .evaluate = join_of,
     .signature = "join(list: list<T>, separator: string) -> string", .doc = "the elements shown as text, with the separator between them"},
    {.name = "append", .params = {{"list"}, {"x"}}, .typing = Typing::appended, .evaluate = append_of,
     .signature = "append(list: list<T>, x: T) -> list<T>", .doc = "the list with x added at its end (the list itself is a value and does not change)"},
    {.name = "range", .params = {{"n", "the count of `range`"}}, .typing = Typing::int_range, .evaluate = range_of,
     .signature = "range(n: int) -> list<int>", .doc = "the ints 0, 1, …, n - 1; a fault when n < 0, and one operation of the budget per element"},
    {.name = "starts_with", .params = {{"s"}, {"prefix"}}, .typing = Typing::string_test, .evaluate = starts_with_of,
     .signature = "starts_with(s: string, prefix: string) -> bool", .doc = "whether s begins with prefix, byte for byte"},
    {.name = "ends_with", .params = {{"s"}, {"suffix"}}, .typing = Typing::string_test, .evaluate = ends_with_of,
     .signature = "ends_with(s: string, suffix: string) -> bool", .doc = "whether s ends with suffix, byte for byte"},
    {.name = "split", .params = {{"s"}, {"separator"}}, .typing = Typing::string_split, .evaluate = split_of,
     .signature = "split(s: string, separator: string) -> list<string>",
     .doc = "the pieces of s between the separators, empty ones kept, as Python's `s.split(separator)`; a fault for an empty separator"},
    {.name = "fail", .params = {{"message", "the message of `fail`"}}, .typing = Typing::failure, .evaluate = fail_of,
     .signature = "fail(message: string) -> T",
     .doc = "never yields: a fault with the message, at the call (a `match` arm or an `if` branch that must not be reached); it fits any type"},
    {.name = "gamma", .params = {{"shape", "`shape`"}, {"scale", "`scale`"}, {"loc", "`loc`", false, 0.0}}, .arity = Arity::named,
     .required = 2, .typing = Typing::distribution, .evaluate = continuous<num::Family::gamma>,
     .signature = "gamma(shape: number, scale: number, loc: number = 0) -> distribution",
     .doc = "the gamma distribution, shifted by loc; discretise it to reduce over it"},
    {.name = "normal", .params = {{"mean", "`mean`"}, {"sd", "`sd`"}}, .arity = Arity::named, .required = 2, .typing = Typing::distribution,
     .evaluate = continuous<num::Family::normal>, .signature = "normal(mean: number, sd: number) -> distribution",
     .doc = "the normal distribution; discretise it to reduce over it"},
    {.name = "beta", .params = {{"a", "`a`"}, {"b", "`b`"}, {"lo", "`lo`", false, 0.0}, {"hi", "`hi`", false, 1.0}}, .arity = Arity::named,
     .required = 2, .typing = Typing::distribution, .evaluate = continuous<num::Family::beta>,
     .signature = "beta(a: number, b: number, lo: number = 0, hi: number = 1) -> distribution",
     .doc = "the beta distribution over [lo, hi]; discretise it to reduce over it"},
    {.name = "discretise",
     .params = {{"distribution", "the distribution to discretise"}, {"from", "a bin bound"}, {"to", "a bin bound"}, {"width", "a bin bound"},
                {"by", "`by`", true}},
     .arity = Arity::named, .required = 5, .typing = Typing::discretise, .evaluate = discretise_of,
     .signature = "discretise(distribution, from: number, to: number, width: number, by: mass or density) -> dist",
     .doc = "the distribution's bins from `from` to `to`, each `width` wide, with constant bounds (below)"},
    {.name = "concat", .typing = Typing::interpolation, .evaluate = interpolate, .signature = "\"…{x}…\"",
     .doc = "string interpolation: the parts shown as text, joined", .callable = false},
    {.name = "clamp",
     .params = {{"x", "the value to clamp"}, {"lo", "the lower bound of `clamp`"}, {"hi", "the upper bound of `clamp`"}},
     .typing = Typing::numbers_keep_kind, .evaluate = clamp_of, .monotone = Monotone::in_every,
     .signature = "clamp(x: int, lo: int, hi: int) -> int | clamp(x: number, lo: number, hi: number) -> number",
     .doc = "lo when x is below it, hi when x is above it, else x, compared exactly; a fault when lo > hi or an argument is nan"},
    {.name = "random", .typing = Typing::numbers_to_number, .evaluate = random_of, .signature = "random() -> number",
     .doc = "the run's next draw in [0, 1), as Python's `random.random()` (world half only; needs a seed)", .draws = true},
    {.name = "randrange", .params = {{"start", "an argument of `randrange`"}, {"stop", "an argument of `randrange`"}, {"step", "the step of `randrange`"}},
     .typing = Typing::random_range, .evaluate = randrange_of,
     .signature = "randrange(start: int, stop: int, step: int = 1) -> int",
     .doc = "a uniform draw from range(start, stop, step), as Python's `random.randrange`, and randrange(stop) from range(stop); a fault when the range is empty or the step 0",
     .draws = true},
    {.name = "choice", .params = {{"list"}}, .typing = Typing::list_choice, .evaluate = choice_of, .signature = "choice(list: list<T>) -> T",
     .doc = "a uniform draw of one element, as Python's `random.choice`; a fault when the list is empty", .draws = true},
    {.name = "shuffle", .params = {{"list"}}, .typing = Typing::list_shuffle, .evaluate = shuffle_of,
     .signature = "shuffle(list: list<T>) -> list<T>",
     .doc = "the list in the order Python's `random.shuffle` leaves it (a new list: values are immutable)", .draws = true},
};

}  // namespace

std::span<const Builtin> all() { return table; }

const Builtin& at(std::uint32_t index) { return table[index]; }

std::optional<std::uint32_t> find(std::string_view name) {
    for (std::uint32_t i = 0; i < std::size(table); ++i)
        if (table[i].callable && table[i].name == name) return i;
    return std::nullopt;
}

std::uint32_t interpolation() {
    for (std::uint32_t i = 0; i < std::size(table); ++i)
        if (table[i].typing == Typing::interpolation) return i;
    return 0;
}

}  // namespace ethos::builtins
