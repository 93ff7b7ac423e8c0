// Fuzz target: the blackboard's declared ranges. From the bytes a FuzzedDataProvider builds a small
// governor whose inputs are `int in [lo, hi]`, `number in [lo, hi]`, an optional int, a record of
// both and lists of either, with bounds at the edges (0, 2^53 and its neighbours, the largest and
// smallest ints, 9.2e18, 1e300, any), loads it from text (ethos::Policy) and reads a request for
// it (ethos::read_request, as `ethos decide --input` and `serve` do) whose values lie at, just
// inside and just outside those bounds, given as JSON ints, unsigned ints beyond the int range and
// doubles. When the request is accepted, every value on the blackboard must be of its input's type
// and exactly inside the range as written — the JSON number itself, compared without rounding to
// a double (an int input also keeps the exact int given). A value outside its declared range that
// gets accepted is a finding; refusing a request is a pass, and so is a policy the checker refuses
// (a range whose bounds it cannot take). Its first finding, an int rounding onto a bound past 2^53,
// is tests/decide/int_range_*.args.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/access.hpp"
#include "common.hpp"
#include "ethos/json.hpp"

namespace {

using namespace ethos;
using nlohmann::json;

constexpr std::int64_t min_int = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t max_int = std::numeric_limits<std::int64_t>::max();

// A scalar's declared type, with its bounds exactly as written.
struct Scalar {
    bool integer = true;
    std::int64_t ilo = 0, ihi = 0;
    double lo = 0, hi = 0;
};

struct Spec {
    enum Kind { scalar, optional_int, record, list } kind = scalar;
    Scalar a, b;   // a: the scalar, the list's element or the record's field f; b: the record's field g
};

std::string int_literal(std::int64_t v) {
    if (v == min_int) return "-9223372036854775807 - 1";
    return std::to_string(v);
}

std::string number_literal(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::int64_t edge_int(FuzzedDataProvider& in) {
    static constexpr std::int64_t two53 = std::int64_t{1} << 53;
    switch (in.ConsumeIntegralInRange(0, 6)) {
        case 0: return in.ConsumeIntegralInRange<std::int64_t>(-3, 30);
        case 1: return two53 + in.ConsumeIntegralInRange<std::int64_t>(-2, 2);
        case 2: return -two53 + in.ConsumeIntegralInRange<std::int64_t>(-2, 2);
        case 3: return max_int - in.ConsumeIntegralInRange<std::int64_t>(0, 1100);
        case 4: return min_int + in.ConsumeIntegralInRange<std::int64_t>(0, 1100);
        case 5: return (std::int64_t{1} << in.ConsumeIntegralInRange(0, 62)) + in.ConsumeIntegralInRange<std::int64_t>(-1, 1);
        default: return in.ConsumeIntegral<std::int64_t>();
    }
}

double edge_double(FuzzedDataProvider& in) {
    static constexpr double edges[] = {0.0, 0.5, 1.0, 10.0, 1e15, 9007199254740992.0, 9007199254740994.0, 9.2e18,
                                       9223372036854775808.0, 1e300, 0.1, 2.5};
    if (in.ConsumeBool()) {
        const double v = edges[in.ConsumeIntegralInRange<std::size_t>(0, std::size(edges) - 1)];
        return in.ConsumeBool() ? -v : v;
    }
    double v = in.ConsumeFloatingPoint<double>();
    if (v != 0 && std::fabs(v) < 1e-300) v = 0;
    return v;
}

Scalar scalar(FuzzedDataProvider& in, bool integer) {
    Scalar s;
    s.integer = integer;
    if (s.integer) {
        s.ilo = edge_int(in);
        s.ihi = in.ConsumeIntegralInRange(0, 3) == 0 ? s.ilo : edge_int(in);
        if (s.ilo > s.ihi) std::swap(s.ilo, s.ihi);
    } else {
        s.lo = edge_double(in);
        s.hi = in.ConsumeIntegralInRange(0, 3) == 0 ? s.lo : edge_double(in);
        if (s.lo > s.hi) std::swap(s.lo, s.hi);
    }
    return s;
}

std::string type_text(const Scalar& s) {
    return s.integer ? "int in [" + int_literal(s.ilo) + ", " + int_literal(s.ihi) + "]"
                     : "number in [" + number_literal(s.lo) + ", " + number_literal(s.hi) + "]";
}

// A JSON number at, near or far from the scalar's bounds.
json value(FuzzedDataProvider& in, const Scalar& s) {
    auto near = [&](std::int64_t v) -> json {
        std::int64_t d = in.ConsumeIntegralInRange<std::int64_t>(-2, 2), r = 0;
        if (__builtin_add_overflow(v, d, &r)) return v;
        return r;
    };
    switch (in.ConsumeIntegralInRange(0, 7)) {
        case 0: return s.integer ? near(s.ilo) : json(std::nextafter(s.lo, -INFINITY));
        case 1: return s.integer ? near(s.ihi) : json(std::nextafter(s.hi, INFINITY));
        case 2: return s.integer ? json(s.ilo) : json(s.lo);
        case 3: return s.integer ? json(s.ihi) : json(s.hi);
        case 4: {   // the other kind of JSON number
            if (s.integer) return static_cast<double>(in.ConsumeBool() ? s.ihi : s.ilo) + in.ConsumeIntegralInRange(-1, 1) * 0.5;
            const double b = in.ConsumeBool() ? s.hi : s.lo;
            if (!(std::fabs(b) < 9.2e18)) return edge_int(in);
            return near(static_cast<std::int64_t>(b));
        }
        case 5: return std::numeric_limits<std::uint64_t>::max() - in.ConsumeIntegralInRange<std::uint64_t>(0, 1u << 20);
        case 6: return edge_int(in);
        default: return edge_double(in);
    }
}

// Whether the JSON number `j`, exactly, lies in the scalar's range; and whether the blackboard
// holds it as it should.
bool exactly_inside(const json& j, const Scalar& s) {
    // long double holds every int64, uint64 and double exactly (x86-64: a 64-bit significand).
    long double x = 0;
    if (j.is_number_unsigned()) x = static_cast<long double>(j.get<std::uint64_t>());
    else if (j.is_number_integer()) x = static_cast<long double>(j.get<std::int64_t>());
    else x = static_cast<long double>(j.get<double>());
    if (s.integer) return static_cast<long double>(s.ilo) <= x && x <= static_cast<long double>(s.ihi);
    return static_cast<long double>(s.lo) <= x && x <= static_cast<long double>(s.hi);
}

std::string check_held(const json& j, const Scalar& s, const graph::Value& v, const std::string& path) {
    if (s.integer) {
        if (v.kind != graph::Kind::integer) return path + ": an int input holds something else";
        if (!exactly_inside(j, s)) return path + ": " + j.dump() + " is outside [" + int_literal(s.ilo) + ", " + int_literal(s.ihi) + "] but was accepted";
        if (static_cast<long double>(v.integer) != (j.is_number_unsigned()   ? static_cast<long double>(j.get<std::uint64_t>())
                                                    : j.is_number_integer() ? static_cast<long double>(j.get<std::int64_t>())
                                                                            : static_cast<long double>(j.get<double>())))
            return path + ": " + j.dump() + " is held as " + std::to_string(v.integer);
        return "";
    }
    if (v.kind != graph::Kind::number) return path + ": a number input holds something else";
    if (!std::isfinite(v.number)) return path + ": a number input holds " + number_literal(v.number);
    if (!exactly_inside(j, s))
        return path + ": " + j.dump() + " is outside [" + number_literal(s.lo) + ", " + number_literal(s.hi) + "] but was accepted (held as " +
               number_literal(v.number) + ")";
    if (!(v.number >= s.lo && v.number <= s.hi)) return path + ": " + j.dump() + " is held as " + number_literal(v.number) + ", outside its range";
    return "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& dir = fuzz::one_behaviour_folder("blackboard", "blackboard.csv");
    FuzzedDataProvider in(data, size);
    std::vector<Spec> specs(static_cast<std::size_t>(in.ConsumeIntegralInRange(1, 4)));
    std::string text = "import std.psrb;\n\n";
    bool has_record = false;
    for (std::size_t i = 0; i < specs.size(); ++i) {
        Spec& s = specs[i];
        s.kind = static_cast<Spec::Kind>(in.ConsumeIntegralInRange(0, 3));
        s.a = scalar(in, s.kind == Spec::optional_int || in.ConsumeBool());
        const std::string name = "i" + std::to_string(i);
        switch (s.kind) {
            case Spec::scalar: text += "input " + name + ": " + type_text(s.a) + ";\n"; break;
            case Spec::optional_int:
                text += "input " + name + ": " + type_text(s.a) + "?;\n";
                break;
            case Spec::record:
                if (has_record) {   // one record type: its fields are the first record's
                    s = specs[static_cast<std::size_t>(std::find_if(specs.begin(), specs.end(), [](const Spec& x) { return x.kind == Spec::record; }) - specs.begin())];
                } else {
                    s.b = scalar(in, in.ConsumeBool());
                    text += "record R { f: " + type_text(s.a) + ", g: " + type_text(s.b) + " }\n";
                    has_record = true;
                }
                text += "input " + name + ": R;\n";
                break;
            case Spec::list: text += "input " + name + ": list<" + type_text(s.a) + ">;\n"; break;
        }
    }
    const std::string file = (dir / "blackboard.policy").string();
    text += fuzz::one_behaviour_governor("blackboard", "blackboard.csv") + "}\n";
    Loaded<Policy> policy = Policy::load(std::vector<Source>{{file, text}});
    if (!policy) return 0;

    json bb = json::object();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const Spec& s = specs[i];
        json& v = bb["i" + std::to_string(i)];
        switch (s.kind) {
            case Spec::scalar: v = value(in, s.a); break;
            case Spec::optional_int: v = in.ConsumeIntegralInRange(0, 3) == 0 ? json(nullptr) : value(in, s.a); break;
            case Spec::record: v = {{"f", value(in, s.a)}, {"g", value(in, s.b)}}; break;
            case Spec::list: {
                v = json::array();
                for (int n = in.ConsumeIntegralInRange(0, 3); n > 0; --n) v.push_back(value(in, s.a));
                break;
            }
        }
    }
    const json request = {{"character", "middling"}, {"candidates", {"act"}}, {"blackboard", bb}};
    auto read = read_request(*policy.value, request);
    if (!read) return 0;
    const detail::BlackboardData& held = detail::Access::data(read->blackboard);
    const governor::Program& program = detail::Access::data(*policy.value)->program();
    std::string problems;
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const Spec& s = specs[i];
        const std::string name = "i" + std::to_string(i);
        std::size_t at = 0;
        while (at < program.inputs.size() && program.inputs[at].name != name) ++at;
        if (at == program.inputs.size()) fuzz::finding("an input of the policy is missing", name);
        const graph::Value& v = held.values.at(at);
        const json& j = bb[name];
        switch (s.kind) {
            case Spec::scalar: problems += check_held(j, s.a, v, name); break;
            case Spec::optional_int:
                if (j.is_null()) {
                    if (v.kind != graph::Kind::none) problems += name + ": null is held as a value";
                } else {
                    problems += check_held(j, s.a, v, name);
                }
                break;
            case Spec::record:
                if (!v.items || v.items->size() != 2) {
                    problems += name + ": a record input does not hold its two fields";
                    break;
                }
                problems += check_held(j["f"], s.a, (*v.items)[0], name + ".f");
                problems += check_held(j["g"], s.b, (*v.items)[1], name + ".g");
                break;
            case Spec::list:
                if (!v.items || v.items->size() != j.size()) {
                    problems += name + ": a list input does not hold its elements";
                    break;
                }
                for (std::size_t k = 0; k < j.size(); ++k) problems += check_held(j[k], s.a, (*v.items)[k], name + "[" + std::to_string(k) + "]");
                break;
        }
        if (!problems.empty()) break;
    }
    if (!problems.empty()) fuzz::finding("read_request accepted a value outside its declared type or range", problems + "\n" + text + "\n" + request.dump());
    return 0;
}
