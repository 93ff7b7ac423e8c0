// What the decision targets share: a request of the right shape for a policy, read from fuzzed
// bytes by a FuzzedDataProvider (every input of its type: edge numbers, enum members or labels,
// records, lists, none), so that nearly every input reaches the governor.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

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

inline json value(FuzzedDataProvider& in, const graph::InputType& t, const graph::GovernorProgram& p, int depth) {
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

inline json structured_request(FuzzedDataProvider& in, const graph::GovernorProgram& p) {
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

}  // namespace ethos::fuzz
