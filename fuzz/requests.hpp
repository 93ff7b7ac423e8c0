// What the decision targets share: a request of the right shape for a policy, read from fuzzed
// bytes by a FuzzedDataProvider (every input of its type: edge numbers, enum members or labels,
// records, lists, none), so that nearly every input reaches the governor; and the check that a
// blackboard read_request accepted holds only values of the inputs' declared types and ranges.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "api/access.hpp"

namespace ethos::fuzz {

using nlohmann::json;

inline double number(FuzzedDataProvider& in) {
    static constexpr std::array<double, 12> edges = {
        0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 5e-324, 1e308, -1e308, std::numeric_limits<double>::max(), 1e15, 0.1};
    if (in.ConsumeBool()) return edges[in.ConsumeIntegralInRange<std::size_t>(0, edges.size() - 1)];
    return in.ConsumeFloatingPoint<double>();  // always finite, as the decoder requires
}

inline std::int64_t integer(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange(0, 3)) {
        case 0: return in.ConsumeIntegralInRange<std::int64_t>(-3, 40);
        case 1: return std::numeric_limits<std::int64_t>::max() - in.ConsumeIntegralInRange<std::int64_t>(0, 2);
        case 2: return std::numeric_limits<std::int64_t>::min() + in.ConsumeIntegralInRange<std::int64_t>(0, 2);
        default: return in.ConsumeIntegral<std::int64_t>();
    }
}

inline json value(FuzzedDataProvider& in, const graph::InputType& t, const governor::Program& p, int depth) {
    using Kind = graph::InputType::Kind;
    if (t.optional && in.ConsumeIntegralInRange(0, 3) == 0) return nullptr;
    switch (t.kind) {
        case Kind::number: return number(in);
        case Kind::integer: return integer(in);
        case Kind::boolean: return in.ConsumeBool();
        case Kind::string: {
            std::string s = in.ConsumeRandomLengthString(24);
            for (char& c : s) c = static_cast<char>(' ' + static_cast<unsigned char>(c) % 95);  // printable ASCII
            return s;
        }
        case Kind::enumeration: {
            const graph::EnumDesc& e = p.enums[t.ref];
            if (e.members.empty()) return "";
            const std::size_t m = in.ConsumeIntegralInRange<std::size_t>(0, e.members.size() - 1);
            return in.ConsumeBool() && m < e.labels.size() ? e.labels[m] : e.members[m];
        }
        case Kind::behaviour:
            return p.behaviours.empty() ? "" : p.behaviours[in.ConsumeIntegralInRange<std::size_t>(0, p.behaviours.size() - 1)];
        case Kind::record: {
            json r = json::object();
            const graph::RecordDesc& d = p.records[t.ref];
            for (std::size_t i = 0; i < d.fields.size() && i < t.parts.size(); ++i) r[d.fields[i]] = value(in, t.parts[i], p, depth + 1);
            return r;
        }
        case Kind::list: {
            json l = json::array();
            const int n = depth > 3 || t.parts.empty() ? 0 : in.ConsumeIntegralInRange(0, 4);
            for (int i = 0; i < n; ++i) l.push_back(value(in, t.parts[0], p, depth + 1));
            return l;
        }
    }
    return nullptr;
}

inline json structured_request(FuzzedDataProvider& in, const governor::Program& p) {
    json r = json::object();
    if (in.ConsumeBool() && !p.characters.empty()) {
        r["character"] = p.characters[in.ConsumeIntegralInRange<std::size_t>(0, p.characters.size() - 1)].name;
    } else {
        json c = json::object();
        for (const graph::TraitDesc& t : p.traits) {
            const double v = in.ConsumeBool() ? (in.ConsumeBool() ? t.lo : t.hi) : in.ConsumeFloatingPointInRange(t.lo, t.hi);
            c[t.name] = t.integer ? json(static_cast<std::int64_t>(v)) : json(v);
        }
        r["character"] = c;
    }
    json candidates = json::array();
    const int n = in.ConsumeIntegralInRange(1, 6);
    for (int i = 0; i < n && !p.behaviours.empty(); ++i)
        candidates.push_back(p.behaviours[in.ConsumeIntegralInRange<std::size_t>(0, p.behaviours.size() - 1)]);
    r["candidates"] = candidates;
    json bb = json::object();
    for (const graph::InputDesc& input : p.inputs) bb[input.name] = value(in, input.type, p, 0);
    r["blackboard"] = bb;
    return r;
}

// Why `v` is not a value of the declared type `t` (its kind, its [lo, hi] compared exactly — an int
// against a double bound without rounding the int — an enum member or behaviour that exists, a
// record with every field, a list of such elements); empty when it is one.
inline std::string outside_declared(const graph::InputType& t, const graph::Value& v, const governor::Program& p,
                                    const std::string& path) {
    using Kind = graph::InputType::Kind;
    using VK = graph::Kind;
    if (v.kind == VK::none) return t.optional ? "" : path + ": none for an input that is not optional";
    // long double holds every int64 and every double exactly (x86-64: a 64-bit significand).
    auto in_range = [&](long double x) -> std::string {
        if ((t.lo && x < static_cast<long double>(*t.lo)) || (t.hi && x > static_cast<long double>(*t.hi)))
            return path + ": " + (v.kind == VK::integer ? std::to_string(v.integer) : json(v.number).dump()) + " is outside its declared range";
        return "";
    };
    switch (t.kind) {
        case Kind::number:
            if (v.kind != VK::number) return path + ": a number input holds another kind of value";
            if (!std::isfinite(v.number)) return path + ": a number input holds a value that is not finite";
            return in_range(static_cast<long double>(v.number));
        case Kind::integer:
            if (v.kind != VK::integer) return path + ": an int input holds another kind of value";
            return in_range(static_cast<long double>(v.integer));
        case Kind::boolean: return v.kind == VK::boolean ? "" : path + ": a bool input holds another kind of value";
        case Kind::string: return v.kind == VK::string ? "" : path + ": a string input holds another kind of value";
        case Kind::enumeration:
            if (v.kind != VK::enumeration || v.ref != t.ref || v.member >= p.enums[t.ref].members.size())
                return path + ": not a member of the input's enumeration";
            return "";
        case Kind::behaviour:
            return v.kind == VK::behaviour && v.ref < p.behaviours.size() ? "" : path + ": not a behaviour of the policy";
        case Kind::record: {
            if (!v.items || v.items->size() != t.parts.size()) return path + ": a record without its fields";
            const graph::RecordDesc& d = p.records[t.ref];
            for (std::size_t i = 0; i < t.parts.size(); ++i)
                if (std::string why = outside_declared(t.parts[i], (*v.items)[i], p, path + "." + (i < d.fields.size() ? d.fields[i] : "?"));
                    !why.empty())
                    return why;
            return "";
        }
        case Kind::list: {
            if (!v.items || t.parts.empty()) return path + ": a list input holds no list";
            for (std::size_t i = 0; i < v.items->size(); ++i)
                if (std::string why = outside_declared(t.parts[0], (*v.items)[i], p, path + "[" + std::to_string(i) + "]"); !why.empty())
                    return why;
            return "";
        }
    }
    return "";
}

// The same for every input of an accepted blackboard.
inline std::string outside_declared(const Blackboard& blackboard, const governor::Program& p) {
    const detail::BlackboardData& held = detail::Access::data(blackboard);
    if (held.values.size() != p.inputs.size()) return "the blackboard does not hold one value per input";
    for (std::size_t i = 0; i < p.inputs.size(); ++i)
        if (std::string why = outside_declared(p.inputs[i].type, held.values[i], p, "blackboard." + p.inputs[i].name); !why.empty())
            return why;
    return "";
}

}  // namespace ethos::fuzz
