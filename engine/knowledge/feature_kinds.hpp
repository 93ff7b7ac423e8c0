// The registry of feature kinds and numeric transforms. Everything about one — the name a policy
// writes, the types its query may have, its parameters and their checks, how a case-file cell is
// read, how it is fitted and coded, and which distance term it adds — is one entry here, read by
// the checker, the compiler, the case-base loader, retrieval and docs/language.md (kept equal to
// this file by tests/feature_kinds_test.cpp). Adding a kind is an enumerator and an entry in
// this file, plus its tests and docs; the engine's own code names no kind.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/knowledge/cell.hpp"
#include "engine/knowledge/fit.hpp"

namespace ethos::kb {

enum class Kind : std::uint8_t { categorical, numeric, ignored, boolean, set };   // `kinds` below, in order
enum class Transform : std::uint8_t { raw, minmax, yeo_johnson };            // `transforms` below, in order

// A fitted encoder of one numeric feature.
struct Encoder {
    Transform transform = Transform::raw;
    double lambda = 1.0, mean = 0.0, scale = 1.0;   // yeo_johnson (standardised)
    double min = 0.0, max = 1.0;                    // minmax
    double encode(double x) const;
};

// How the engine codes a feature's values, one double per case and per query.
enum class Coding : std::uint8_t {
    categories,   // the index among the sorted distinct case values (CaseBase::categories), −1 unknown
    transform,    // a number through the feature's fitted transform (an Encoder)
    own,          // the kind's `code`: a case's or a query's Value to a number, or missing
    none,         // not compared: a present value is 0, a missing one NaN (it still must be present)
    set,          // a set of texts (Value::Tag::set), kept as such: a present value is 0, a missing one NaN
};

// The distance term of a feature: a switch in retrieval's hot loop, not a call per term.
enum class Metric : std::uint8_t {
    none,                  // no term
    value_difference,      // the value-difference metric on category codes, fitted on the query's subset
    absolute_difference,   // |case code − query code|: L1 on encoded numbers, Hamming on 0/1 codes
    jaccard,               // |A Δ B| / |A ∪ B| on Coding::set values, 0 when both are empty (no kd-tree coordinate)
};

// The types a feature's query may have, in engine terms (the checker maps its types onto these).
struct QueryTypes {
    bool any = false;
    bool number = false, integer = false, boolean = false, string = false, enumeration = false, behaviour = false;
    bool list = false;   // a list of strings, enums or behaviours (its elements' texts, as a set)
};

// A case-file cell as read for a kind: its value, and whether it makes the column one of text
// (Coding::categories: a text column keeps null as the category `None`).
struct ReadCell {
    Value value;
    bool text = false;
};

struct KindEntry {
    Kind kind;
    std::string_view name;           // as a policy writes it
    std::string_view doc;            // its line in docs/language.md
    bool transforms;                 // takes a transform (`raw` when none is written)
    QueryTypes query;                // the types its query may have
    std::string_view query_code;     // the diagnostic for a query of another type, and what it wants:
    std::string_view query_wants;    // "a numeric feature's query must be a number, not string"
    Coding coding;
    Metric metric;
    // A case-file cell (never an array or an object) as a value, or an Error saying what is wrong.
    Result<ReadCell> (*read)(Cell& cell);
    std::optional<double> (*code)(const Value& v);   // Coding::own: the code of a case's or a query's value
};

struct TransformEntry {
    Transform transform;
    std::string_view name;
    std::string_view doc;
    std::array<std::string_view, 3> params;   // what a policy may pin, in order
    std::size_t param_count;                  // 0: nothing to pin or to fit
    // The problem of a pinned set, or empty (the loader has checked each is finite).
    std::string_view (*check_pinned)(const std::array<double, 3>& p);
    Encoder (*pin)(const std::array<double, 3>& p);
    // The fit on `present` (the non-missing values) and `column` (every case, NaN when missing).
    Result<Encoder> (*fit)(std::span<const double> present, std::span<const double> column);
    double (*encode)(const Encoder& e, double x);
};

// ---------------------------------------------------------------------------------------------
// The kinds
// ---------------------------------------------------------------------------------------------
namespace kinds_detail {

inline Result<ReadCell> read_categorical(Cell& c) {
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return ReadCell{};
    case Cell::Tag::boolean:
        return Error{"expected a number, a string or null, not " + spelled(c)};
    case Cell::Tag::text:
        return ReadCell{Value::of(std::move(c.text)), true};
    case Cell::Tag::raw: {
        double x = 0.0;
        const bool text = parse_double(c.text, x) != Parsed::ok;
        return ReadCell{Value::of(std::move(c.text)), text};   // a column of numbers is converted once read
    }
    default: {
        auto x = cell_number(c);
        if (!x) return x.error();
        return ReadCell{Value::of(*x.value())};
    }
    }
}

inline Result<ReadCell> read_numeric(Cell& c) {
    auto x = cell_number(c);
    if (!x) return x.error();
    return ReadCell{x.value() ? Value::of(*x.value()) : Value::missing()};
}

// Kept for reports: text as text, anything else as a number when it is one.
inline Result<ReadCell> read_ignored(Cell& c) {
    double x = 0.0;
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return ReadCell{};
    case Cell::Tag::text:
        return ReadCell{Value::of(std::move(c.text))};
    case Cell::Tag::raw:
        return ReadCell{parse_double(c.text, x) == Parsed::ok ? Value::of(x) : Value::of(std::move(c.text))};
    case Cell::Tag::boolean:
        return ReadCell{Value::of(c.number)};
    default: {
        auto n = cell_number(c);
        if (!n) return n.error();
        return ReadCell{Value::of(*n.value())};
    }
    }
}

// JSON true / false; in CSV the spellings pandas reads as booleans. Null or an empty CSV cell is
// missing, as in a numeric feature. Kept as the text "true" / "false", as the governor's query is.
inline Result<ReadCell> read_boolean(Cell& c) {
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return ReadCell{};
    case Cell::Tag::boolean:
        return ReadCell{Value::of(std::string(c.number != 0 ? "true" : "false"))};
    case Cell::Tag::raw:
        if (c.text == "true" || c.text == "True" || c.text == "TRUE") return ReadCell{Value::of(std::string("true"))};
        if (c.text == "false" || c.text == "False" || c.text == "FALSE") return ReadCell{Value::of(std::string("false"))};
        break;
    default:
        break;
    }
    return Error{"expected true or false, not " + spelled(c)};
}

// A JSON array of strings (the reader hands it over as its text) or, in CSV, a cell written as one
// (`["living"]`, quoted as CSV needs when it holds a comma). Null, or an empty CSV cell, is missing,
// so a query carrying the feature makes the case ineligible; `[]` is the empty set.
inline Result<ReadCell> read_set(Cell& c) {
    switch (c.tag) {
    case Cell::Tag::absent:
    case Cell::Tag::null:
        return ReadCell{};
    case Cell::Tag::array:
    case Cell::Tag::raw: {
        auto items = string_array(c.text);
        if (!items) return items.error();
        return ReadCell{Value::of_set(std::move(items.value()))};
    }
    default:
        break;
    }
    return Error{"expected a set, a JSON array of strings such as [\"a\", \"b\"], not " + spelled(c)};
}

// true 1, false 0; anything else (a query can only be a bool) is missing.
inline std::optional<double> code_boolean(const Value& v) {
    if (v.tag != Value::Tag::text) return std::nullopt;
    if (v.text == "true") return 1.0;
    if (v.text == "false") return 0.0;
    return std::nullopt;
}

}  // namespace kinds_detail

inline constexpr auto kinds = std::to_array<KindEntry>({
    {Kind::categorical, "categorical",
     "compared by the value-difference metric, fitted on the cases that share the query's partition; a value no case has "
     "is at distance 0 from every case; JSON null, or an empty CSV cell, in a column of text is its own category `None`",
     false, {.integer = true, .boolean = true, .string = true, .enumeration = true, .behaviour = true}, "E0359",
     "an enum, behaviour, string, bool or int", Coding::categories, Metric::value_difference, &kinds_detail::read_categorical,
     nullptr},
    {Kind::numeric, "numeric",
     "a number, encoded by its transform and compared by the absolute difference; null, or an empty CSV cell, is missing",
     true, {.number = true, .integer = true}, "E0358", "a number", Coding::transform, Metric::absolute_difference,
     &kinds_detail::read_numeric, nullptr},
    {Kind::ignored, "ignored", "kept with each case for reports but not compared (when the query carries it, a case still needs a value)", false,
     {.any = true}, "", "", Coding::none, Metric::none, &kinds_detail::read_ignored, nullptr},
    {Kind::boolean, "boolean",
     "`true` or `false` (JSON booleans; in CSV `true`, `True`, `TRUE`, `false`, `False`, `FALSE`), compared by the Hamming "
     "distance: 0 when equal, 1 when not; null, or an empty CSV cell, is missing",
     false, {.boolean = true}, "E0339", "a bool", Coding::own, Metric::absolute_difference, &kinds_detail::read_boolean,
     &kinds_detail::code_boolean},
    {Kind::set, "set",
     "a JSON array of strings (in CSV, a cell written as one: `[\"living\"]`), taken as a set and compared by the Jaccard "
     "distance: the elements in one set only over the elements in either, 0 when both are empty; the query's list is "
     "taken as a set too; null, or an empty CSV cell, is missing",
     false, {.list = true}, "E0570", "a list of strings, enums or behaviours", Coding::set, Metric::jaccard,
     &kinds_detail::read_set, nullptr},
});

// ---------------------------------------------------------------------------------------------
// The transforms of numeric features
// ---------------------------------------------------------------------------------------------
namespace kinds_detail {

inline std::string_view no_problem(const std::array<double, 3>&) { return {}; }

inline Encoder pin_raw(const std::array<double, 3>&) { return Encoder{}; }
inline Result<Encoder> fit_raw(std::span<const double>, std::span<const double>) { return Encoder{}; }
inline double encode_raw(const Encoder&, double x) { return x; }

inline Encoder pin_minmax(const std::array<double, 3>& p) {
    Encoder e;
    e.transform = Transform::minmax;
    e.min = p[0];
    e.max = p[1];
    return e;
}
inline Result<Encoder> fit_minmax(std::span<const double> present, std::span<const double>) {
    double lo = present[0], hi = present[0];
    for (const double x : present) {   // as std::min_element / max_element: the first of equals
        if (x < lo) lo = x;
        if (hi < x) hi = x;
    }
    return pin_minmax({lo, hi, 0.0});
}
// sklearn's MinMaxScaler to [0, 1]: scale = 1/range (a range below 10·eps counts as 1),
// offset = 0 − min·scale, code = x·scale + offset.
inline double encode_minmax(const Encoder& e, double x) {
    double range = e.max - e.min;
    if (range < 10 * std::numeric_limits<double>::epsilon()) range = 1.0;
    const double scale = 1.0 / range;
    const double offset = 0.0 - e.min * scale;
    return x * scale + offset;
}

inline std::string_view check_yeo_johnson(const std::array<double, 3>& p) {
    return p[2] == 0.0 ? "a pinned scale of 0" : "";
}
inline Encoder pin_yeo_johnson(const std::array<double, 3>& p) {
    Encoder e;
    e.transform = Transform::yeo_johnson;
    e.lambda = p[0];
    e.mean = p[1];
    e.scale = p[2];
    return e;
}
// λ by maximum likelihood, then sklearn's StandardScaler on the transformed column.
inline Result<Encoder> fit_yeo_johnson(std::span<const double> present, std::span<const double> column) {
    const auto lambda = detail::fit_yeo_johnson_lambda(present);
    if (!lambda) return Error{"the yeo_johnson fit found no bracket for lambda"};
    std::vector<double> transformed(column.size());
    for (std::size_t i = 0; i < column.size(); ++i)
        transformed[i] = std::isnan(column[i]) ? column[i] : detail::yeo_johnson(column[i], *lambda);
    const auto s = detail::fit_standardisation(transformed, present.size());
    return pin_yeo_johnson({*lambda, s.mean, s.scale});
}
inline double encode_yeo_johnson(const Encoder& e, double x) { return (detail::yeo_johnson(x, e.lambda) - e.mean) / e.scale; }

}  // namespace kinds_detail

inline constexpr auto transforms = std::to_array<TransformEntry>({
    {Transform::raw, "raw", "the number as it is (the default)", {}, 0, &kinds_detail::no_problem, &kinds_detail::pin_raw,
     &kinds_detail::fit_raw, &kinds_detail::encode_raw},
    {Transform::minmax, "minmax", "scaled to [0, 1] by the smallest and largest value of the cases, or pinned: `minmax(min: …, max: …)`",
     {"min", "max"}, 2, &kinds_detail::no_problem, &kinds_detail::pin_minmax, &kinds_detail::fit_minmax,
     &kinds_detail::encode_minmax},
    {Transform::yeo_johnson, "yeo_johnson",
     "the Yeo-Johnson power transform with λ fitted by maximum likelihood, then standardised, or pinned: "
     "`yeo_johnson(lambda: …, mean: …, scale: …)` (a scale of 0 is refused)",
     {"lambda", "mean", "scale"}, 3, &kinds_detail::check_yeo_johnson, &kinds_detail::pin_yeo_johnson,
     &kinds_detail::fit_yeo_johnson, &kinds_detail::encode_yeo_johnson},
});

namespace kinds_detail {
template <class Entries>
constexpr bool in_enum_order(const Entries& entries) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if constexpr (requires { entries[i].kind; }) {
            if (static_cast<std::size_t>(entries[i].kind) != i) return false;
        } else {
            if (static_cast<std::size_t>(entries[i].transform) != i) return false;
        }
    }
    return true;
}
static_assert(in_enum_order(kinds) && in_enum_order(transforms), "each entry sits at its enumerator's index");

// Retrieval's value-difference tables are indexed by category codes. (That an `own`-coded kind
// has a `code` is checked by tests/feature_kinds_test.cpp: under the sanitizers g++ 12 cannot
// compare a function's address with null in a constant expression.)
constexpr bool codings_fit() {
    for (const KindEntry& k : kinds)
        if (k.metric == Metric::value_difference && k.coding != Coding::categories) return false;
    return true;
}
static_assert(codings_fit(), "a value-difference kind is coded by categories");
}  // namespace kinds_detail

// ---------------------------------------------------------------------------------------------
// Looking entries up (no entry is named below this line)
// ---------------------------------------------------------------------------------------------

inline const KindEntry& entry(Kind k) { return kinds[static_cast<std::size_t>(k)]; }
inline const TransformEntry& entry(Transform t) { return transforms[static_cast<std::size_t>(t)]; }

inline double Encoder::encode(double x) const { return entry(transform).encode(*this, x); }

// By the name a policy writes; empty when there is none.
std::optional<Kind> kind_named(std::string_view name);
std::optional<Transform> transform_named(std::string_view name);

// The names, in registry order (for suggestions), and as a phrase: "raw, minmax and yeo_johnson".
std::vector<std::string> kind_names();
std::vector<std::string> transform_names();
std::string listed(const std::vector<std::string>& names);

// The names of the kinds that take a transform ("numeric"), and of the transforms that take
// parameters ("minmax and yeo_johnson"), for messages.
std::string kinds_with_transforms();
std::string pinnable_transforms();

}  // namespace ethos::kb
