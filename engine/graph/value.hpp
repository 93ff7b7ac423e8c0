// Run-time values of the governor half. Numbers and integers stay distinct, as in the language:
// int + int is an int, int / int a number.
#pragma once

#include <compare>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/numerics/distribution.hpp"

namespace ethos::graph {

enum class Kind : std::uint8_t {
    none, boolean, integer, number, string, enumeration, behaviour, record, list, dist, bin, continuous,
    threshold,   // ref: which of the governor's thresholds, computed when it is compared
};

struct Value {
    Kind kind = Kind::none;
    bool boolean = false;
    std::int64_t integer = 0;
    double number = 0.0;
    std::uint32_t ref = 0;      // enumeration: enum index; behaviour: behaviour index; bin: bin index; record: its type
    std::uint32_t member = 0;   // enumeration: member index
    std::string text;           // string
    std::shared_ptr<const std::vector<Value>> items;   // record fields (declaration order) or list elements
    std::shared_ptr<const num::Bins> bins;             // dist and bin
    num::Continuous continuous;

    Value() = default;
    // A copy or a move touches its string only when it has one: most values are numbers, and
    // copying or moving even an empty std::string costs a call (libstdc++ copies the terminator
    // of its local buffer with memcpy).
    Value(const Value& o)
        : kind(o.kind), boolean(o.boolean), integer(o.integer), number(o.number), ref(o.ref), member(o.member),
          text(o.text.empty() ? std::string() : o.text), items(o.items), bins(o.bins), continuous(o.continuous) {}
    Value(Value&& o) noexcept
        : kind(o.kind), boolean(o.boolean), integer(o.integer), number(o.number), ref(o.ref), member(o.member),
          text(o.text.empty() ? std::string() : std::move(o.text)), items(std::move(o.items)), bins(std::move(o.bins)),
          continuous(o.continuous) {}
    Value& operator=(const Value& o) {
        if (this != &o) *this = Value(o);
        return *this;
    }
    Value& operator=(Value&& o) noexcept {
        kind = o.kind;
        boolean = o.boolean;
        integer = o.integer;
        number = o.number;
        ref = o.ref;
        member = o.member;
        if (!o.text.empty() || !text.empty()) text = std::move(o.text);
        items = std::move(o.items);
        bins = std::move(o.bins);
        continuous = o.continuous;
        return *this;
    }
    // A value a run builds step by step may nest as deep as its steps (a record that contains
    // itself, `c = Chain(next: c)`): destroying it must not recurse once per level.
    ~Value() {
        if (items) release_items();
    }

    static Value none() { return {}; }
    static Value of_bool(bool b) { Value v; v.kind = Kind::boolean; v.boolean = b; return v; }
    static Value of_int(std::int64_t i) { Value v; v.kind = Kind::integer; v.integer = i; return v; }
    static Value of_number(double d) { Value v; v.kind = Kind::number; v.number = d; return v; }
    static Value of_string(std::string s) { Value v; v.kind = Kind::string; v.text = std::move(s); return v; }
    static Value of_enum(std::uint32_t e, std::uint32_t m) { Value v; v.kind = Kind::enumeration; v.ref = e; v.member = m; return v; }
    static Value of_threshold(std::uint32_t id) { Value v; v.kind = Kind::threshold; v.ref = id; return v; }
    static Value of_behaviour(std::uint32_t b) { Value v; v.kind = Kind::behaviour; v.ref = b; return v; }
    static Value of_list(std::vector<Value> xs, Kind kind = Kind::list) {
        Value v; v.kind = kind; v.items = std::make_shared<const std::vector<Value>>(std::move(xs)); return v;
    }
    // Elements already shared (an evaluator's ListPool entry, once filled): no copy, no allocation.
    static Value of_items(std::shared_ptr<const std::vector<Value>> xs, Kind kind = Kind::list, std::uint32_t ref = 0) {
        Value v; v.kind = kind; v.ref = ref; v.items = std::move(xs); return v;
    }
    static Value of_dist(num::Bins b) { Value v; v.kind = Kind::dist; v.bins = std::make_shared<const num::Bins>(std::move(b)); return v; }

    bool is_numeric() const { return kind == Kind::integer || kind == Kind::number; }
    double as_double() const { return kind == Kind::integer ? static_cast<double>(integer) : number; }

private:
    // Releases `items` without recursion and without allocating (evaluator.cpp).
    void release_items() noexcept;
};

// Structural equality, as `==` in the language (an int equals the number of the same value).
bool equal(const Value& a, const Value& b);

// The order of two numbers, exact across int and number as Python's is: an int and a double are
// never rounded to one another (2^53 + 1 is above 2.0^53). Unordered when either is NaN.
std::partial_ordering compare_numbers(const Value& a, const Value& b);

}  // namespace ethos::graph
