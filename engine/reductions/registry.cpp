// The table of reductions (registry.hpp), how the walk evaluates each and how a kernel runs it. The
// checker has already typed the body, so a step reads its value without checking its kind.
#include "engine/reductions/registry.hpp"

#include <cmath>
#include <fmt/format.h>

#include "engine/graph/format.hpp"

namespace ethos::reductions {
namespace {

using graph::Kind;
using graph::Value;

// ------------------------------------------------ count, any, all: a bool body

void start_count(State& s, graph::ListPool&) { s.acc = Value::of_int(0); }
const char* step_count(State& s, Value&& v, const Value&) {
    s.acc.integer += v.boolean ? 1 : 0;
    return nullptr;
}
bool kernel_count(KernelState& k, double v, std::uint32_t) {
    k.acc += v != 0;
    return true;
}
std::optional<Value> kernel_count_result(const KernelState& k, const Value&) { return Value::of_int(static_cast<std::int64_t>(k.acc)); }

template <bool initial>
void start_truth(State& s, graph::ListPool&) {
    s.acc = Value::of_bool(initial);
}
// any (initial false) turns true on a true body; all (initial true) turns false on a false one.
// Every element is stepped either way: the walk's cost does not depend on where the answer is.
template <bool initial>
const char* step_truth(State& s, Value&& v, const Value&) {
    s.acc.boolean = initial ? s.acc.boolean && v.boolean : s.acc.boolean || v.boolean;
    return nullptr;
}
template <bool initial>
bool kernel_truth(KernelState& k, double v, std::uint32_t) {
    k.acc = (initial ? k.acc != 0 && v != 0 : k.acc != 0 || v != 0) ? 1.0 : 0.0;
    return true;
}
std::optional<Value> kernel_truth_result(const KernelState& k, const Value&) { return Value::of_bool(k.acc != 0); }

Value finish_acc(State& s, bool, std::string&) { return std::move(s.acc); }

// ------------------------------------------------ map: any body

void start_map(State& s, graph::ListPool& pool) { s.items = pool.take(); }
const char* step_map(State& s, Value&& v, const Value&) {
    s.items->push_back(std::move(v));
    return nullptr;
}
Value finish_map(State& s, bool, std::string&) { return Value::of_items(std::move(s.items)); }

// ------------------------------------------------ sum, product: a numeric body, int arithmetic while every value is an int

template <std::int64_t unit>
void start_fold(State& s, graph::ListPool&) {
    s.acc = Value::of_int(unit);
}
// unit 0: the sum; unit 1: the product.
template <std::int64_t unit>
const char* step_fold(State& s, Value&& v, const Value&) {
    if (s.acc.kind == Kind::integer && v.kind == Kind::integer) {
        if (unit == 0 ? __builtin_add_overflow(s.acc.integer, v.integer, &s.acc.integer)
                      : __builtin_mul_overflow(s.acc.integer, v.integer, &s.acc.integer))
            return unit == 0 ? "integer overflow in the sum" : "integer overflow in the product";
    } else {
        s.acc = Value::of_number(unit == 0 ? s.acc.as_double() + v.as_double() : s.acc.as_double() * v.as_double());
    }
    return nullptr;
}
template <std::int64_t unit>
Value finish_fold(State& s, bool, std::string& fault) {
    if (s.acc.kind == Kind::number && !std::isfinite(s.acc.number))
        fault = fmt::format("the {} is {}", unit == 0 ? "sum" : "product", graph::python_repr(s.acc.number));
    return std::move(s.acc);
}
template <std::int64_t unit>
bool kernel_fold(KernelState& k, double v, std::uint32_t) {
    k.acc = unit == 0 ? k.acc + v : k.acc * v;
    k.seen = true;
    return std::isfinite(k.acc);   // else the walk's fault
}
// No bin passed the filter: the walk's result is the int it started from (0 or 1).
template <std::int64_t unit>
std::optional<Value> kernel_fold_result(const KernelState& k, const Value&) {
    return k.seen ? Value::of_number(k.acc) : Value::of_int(unit);
}

// ------------------------------------------------ max, min, argmax, argmin: a numeric key

// The first of equal keys wins, like numpy's argmax; keys are ordered exactly across ints and numbers.
template <bool largest>
const char* step_best(State& s, Value&& v, const Value& element) {
    if (v.kind == Kind::number && std::isnan(v.number)) return "the reduction met a NaN";
    const bool better = !s.seen || (largest ? graph::compare_numbers(v, s.acc) > 0 : graph::compare_numbers(v, s.acc) < 0);
    if (better) {
        s.acc = std::move(v);
        s.element = element;
        s.seen = true;
    }
    return nullptr;
}
void start_best(State&, graph::ListPool&) {}
// The best key (max, min) or its element (argmax, argmin); over an empty list `none`, over a
// distribution with no bin passing the filter a fault.
template <bool key>
Value finish_best(State& s, bool over_list, std::string& fault) {
    if (!s.seen) {
        if (!over_list) fault = "the reduction has no element";
        return Value::none();
    }
    return key ? std::move(s.acc) : std::move(s.element);
}
template <bool largest>
bool kernel_best(KernelState& k, double v, std::uint32_t i) {
    if (std::isnan(v)) return false;   // the walk's fault: the reduction met a NaN
    if (!k.seen || (largest ? v > k.acc : v < k.acc)) {
        k.acc = v;
        k.at = i;
        k.seen = true;
    }
    return true;
}
template <bool key>
std::optional<Value> kernel_best_result(const KernelState& k, const Value& source) {
    if (!k.seen) return std::nullopt;   // the walk's fault: the reduction has no element
    if (key) return Value::of_number(k.acc);
    Value bin;
    bin.kind = Kind::bin;
    bin.bins = source.bins;
    bin.ref = k.at;
    return bin;
}

// ------------------------------------------------ the table

constexpr Reduction table[] = {
    {.name = "sum", .body = Body::numeric, .result = Result::body, .start = start_fold<0>, .step = step_fold<0>, .finish = finish_fold<0>,
     .kernel_start = 0, .kernel_step = kernel_fold<0>, .kernel_finish = kernel_fold_result<0>, .monotone = Monotone::in_body,
     .signature = "sum(x in s: int) -> int | sum(x in s: number) -> number",
     .doc = "the sum of the bodies, 0 when there is none; a fault when an int sum overflows or a number sum is not finite"},
    {.name = "max", .body = Body::numeric, .result = Result::body_or_none, .start = start_best, .step = step_best<true>, .finish = finish_best<true>,
     .kernel_start = 0, .kernel_step = kernel_best<true>, .kernel_finish = kernel_best_result<true>, .monotone = Monotone::in_body,
     .signature = "max(x in list: int) -> int? | max(x in dist: number) -> number",
     .doc = "the largest body, the first of equals; over an empty list `none`, over no bin a fault, as is a nan body"},
    {.name = "min", .body = Body::numeric, .result = Result::body_or_none, .start = start_best, .step = step_best<false>, .finish = finish_best<true>,
     .kernel_start = 0, .kernel_step = kernel_best<false>, .kernel_finish = kernel_best_result<true>, .monotone = Monotone::in_body,
     .signature = "min(x in list: int) -> int? | min(x in dist: number) -> number",
     .doc = "the smallest body, the first of equals; over an empty list `none`, over no bin a fault, as is a nan body"},
    {.name = "argmax", .body = Body::numeric, .result = Result::element_or_none, .start = start_best, .step = step_best<true>,
     .finish = finish_best<false>, .kernel_start = 0, .kernel_step = kernel_best<true>, .kernel_finish = kernel_best_result<false>,
     .signature = "argmax(x in list<T>: number) -> T? | argmax(b in dist: number) -> bin",
     .doc = "the first element whose body is the largest; over an empty list `none`, over no bin a fault, as is a nan body"},
    {.name = "argmin", .body = Body::numeric, .result = Result::element_or_none, .start = start_best, .step = step_best<false>,
     .finish = finish_best<false>, .kernel_start = 0, .kernel_step = kernel_best<false>, .kernel_finish = kernel_best_result<false>,
     .signature = "argmin(x in list<T>: number) -> T? | argmin(b in dist: number) -> bin",
     .doc = "the first element whose body is the smallest; over an empty list `none`, over no bin a fault, as is a nan body"},
    {.name = "count", .body = Body::boolean, .result = Result::integer, .start = start_count, .step = step_count, .finish = finish_acc,
     .kernel_start = 0, .kernel_step = kernel_count, .kernel_finish = kernel_count_result,
     .signature = "count(x in s: bool) -> int", .doc = "how many elements have a true body"},
    {.name = "any", .body = Body::boolean, .result = Result::boolean, .start = start_truth<false>, .step = step_truth<false>,
     .finish = finish_acc, .kernel_start = 0, .kernel_step = kernel_truth<false>, .kernel_finish = kernel_truth_result,
     .signature = "any(x in s: bool) -> bool", .doc = "whether some element has a true body (false when there is none)"},
    {.name = "all", .body = Body::boolean, .result = Result::boolean, .start = start_truth<true>, .step = step_truth<true>,
     .finish = finish_acc, .kernel_start = 1, .kernel_step = kernel_truth<true>, .kernel_finish = kernel_truth_result,
     .signature = "all(x in s: bool) -> bool", .doc = "whether every element has a true body (true when there is none)"},
    {.name = "map", .body = Body::any, .result = Result::list_of_body, .start = start_map, .step = step_map, .finish = finish_map,
     .signature = "map(x in s: T) -> list<T>", .doc = "the bodies, in order"},
    {.name = "product", .body = Body::numeric, .result = Result::body, .start = start_fold<1>, .step = step_fold<1>,
     .finish = finish_fold<1>, .kernel_start = 1, .kernel_step = kernel_fold<1>, .kernel_finish = kernel_fold_result<1>,
     .signature = "product(x in s: int) -> int | product(x in s: number) -> number",
     .doc = "the product of the bodies, 1 when there is none; a fault when an int product overflows or a number product is not finite"},
};

}  // namespace

std::span<const Reduction> all() { return table; }

const Reduction& at(std::uint32_t index) { return table[index]; }

std::optional<std::uint32_t> find(std::string_view name) {
    for (std::uint32_t i = 0; i < std::size(table); ++i)
        if (table[i].name == name) return i;
    return std::nullopt;
}

std::string names() {
    std::string out;
    for (const Reduction& r : table) {
        if (!out.empty()) out += ", ";
        out += r.name;
    }
    return out;
}

std::string reference_section() {
    std::string out(reference_begin);
    out += "Reductions (`s` is a list or a `dist`, whose elements are its bins; a `where` filter keeps the elements it is true of):\n\n";
    for (const Reduction& r : table) {
        out += "- ";
        std::string_view signature = r.signature;
        constexpr std::string_view separator = " | ";
        while (true) {
            const std::size_t cut = signature.find(separator);
            out += '`';
            out += signature.substr(0, cut);
            out += '`';
            if (cut == std::string_view::npos) break;
            out += ", ";
            signature.remove_prefix(cut + separator.size());
        }
        out += ": ";
        out += r.doc;
        out += ".\n";
    }
    out += reference_end;
    return out;
}

}  // namespace ethos::reductions
