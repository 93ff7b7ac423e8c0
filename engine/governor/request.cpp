#include "engine/governor/request.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grammar/suggest.hpp"
#include "grammar/utf8.hpp"

namespace ethos::governor {
namespace {

using graph::InputType;
using graph::Value;
using nlohmann::json;

// A value as an error message shows it: its JSON text, cut after 120 bytes. json::dump recurses
// once per level, so a value nested deeper than 64 levels (a hostile input can nest a million)
// is named, not printed.
std::string shown(const json& j) {
    constexpr std::size_t max_depth = 64, max_bytes = max_shown_bytes;
    // A json built in C++ may hold what JSON text cannot, which dump() would write as null.
    if (j.is_number_float() && !std::isfinite(j.get<double>())) return std::isnan(j.get<double>()) ? "NaN" : j.get<double>() > 0 ? "inf" : "-inf";
    std::vector<std::pair<const json*, std::size_t>> todo{{&j, 0}};
    while (!todo.empty()) {
        const auto [v, depth] = todo.back();
        todo.pop_back();
        if (depth > max_depth) return fmt::format("a value nested more than {} levels deep", max_depth);
        if (v->is_structured())
            for (const json& child : *v) todo.emplace_back(&child, depth + 1);
    }
    return cut_short(j.dump(), max_bytes);
}

// The member of `e` that `text` names, by its name or, failing that, its label: how a request
// writes an enum input and an enum trait's level alike.
std::optional<std::uint32_t> member_named(const graph::EnumDesc& e, std::string_view text) {
    for (std::uint32_t m = 0; m < e.members.size(); ++m)
        if (e.members[m] == text) return m;
    for (std::uint32_t m = 0; m < e.labels.size(); ++m)
        if (e.labels[m] == text) return m;
    return std::nullopt;
}

// What member_named accepts, for a schema's `enum`: the names, then the labels that differ.
std::vector<std::string> member_spellings(const graph::EnumDesc& e) {
    std::vector<std::string> names = e.members;
    for (const std::string& label : e.labels)
        if (std::find(names.begin(), names.end(), label) == names.end()) names.push_back(label);
    return names;
}

}  // namespace

std::optional<std::string> text_problem(std::string_view text) {
    if (const auto bad = check_utf8(text))
        return fmt::format("expected text in strict UTF-8 without NUL bytes, but the string has {} at byte {}", bad->what, bad->at);
    return std::nullopt;
}

std::optional<std::string> integer_problem(double x) {
    constexpr double two_63 = 9223372036854775808.0, two_53 = 9007199254740992.0;
    if (!std::isfinite(x)) return fmt::format("expected an integer, got {}", std::isnan(x) ? "NaN" : x > 0 ? "inf" : "-inf");
    // −2^63 itself is where the numbers just below the int range round to; written as an
    // integer (-9223372036854775808) it is an int and never comes here.
    if (x <= -two_63) return fmt::format("{} is too small for an integer (at least {}, the 64-bit minimum)", x, INT64_MIN);
    if (x >= two_63) return fmt::format("{} is too large for an integer (at most {})", x, INT64_MAX);
    if (std::trunc(x) != x) return fmt::format("expected an integer, got {}", x);
    // 2^53 itself is where 2^53 + 1 rounds to: only below it is every such number exact.
    if (std::fabs(x) >= two_53)
        return fmt::format("{} is not exact as an integer: a number with a fraction or an exponent holds every integer only below "
                           "2^53 ({}); write it as an integer",
                           x, static_cast<std::int64_t>(two_53));
    return std::nullopt;
}

std::optional<std::string> trait_problem(const graph::TraitDesc& t, double v) {
    if (t.enumeration) {
        if (v >= 0 && v < static_cast<double>(t.levels.size()) && v == std::floor(v)) return std::nullopt;
        std::vector<std::string> indexed;
        for (std::size_t i = 0; i < t.levels.size(); ++i) indexed.push_back(fmt::format("{} {}", i, t.levels[i]));
        return fmt::format("{} is not a level of this enum trait: expected the index of one ({})", v, fmt::join(indexed, ", "));
    }
    if (std::isnan(v)) return "expected a number, got NaN";
    if (!(v >= t.lo && v <= t.hi)) return fmt::format("{} is outside its range [{}, {}]", v, t.lo, t.hi);
    if (t.integer && v != std::floor(v)) return fmt::format("{} is not a whole number", v);
    return std::nullopt;
}

std::optional<std::uint32_t> trait_level(const Program& program, const graph::TraitDesc& t, const std::string& text) {
    if (!t.enumeration || *t.enumeration >= program.enums.size()) return std::nullopt;
    return member_named(program.enums[*t.enumeration], text);
}

std::string trait_levels_text(const graph::TraitDesc& t) { return fmt::format("{}", fmt::join(t.levels, ", ")); }

std::optional<std::string> outside(const graph::InputType& t, double value, std::optional<std::int64_t> integer) {
    if (integer && t.int_lo && t.int_hi) {   // an int against an int's range: exactly, not in rounded doubles
        if (*integer >= *t.int_lo && *integer <= *t.int_hi) return std::nullopt;
        return fmt::format("{} is outside its range [{}, {}]", *integer, *t.int_lo, *t.int_hi);
    }
    if ((!t.lo || value >= *t.lo) && (!t.hi || value <= *t.hi)) return std::nullopt;
    const std::string shown = integer ? std::to_string(*integer) : fmt::format("{}", value);
    return fmt::format("{} is outside its range [{}, {}]", shown, t.lo ? fmt::format("{}", *t.lo) : "-inf",
                       t.hi ? fmt::format("{}", *t.hi) : "inf");
}

namespace {

// An integer literal given for a number: against the range exactly (long double holds every int64,
// uint64 and double), then held as the nearest double. 9223372036854775502 rounds to 2^63, which a
// range [2^63, …] would otherwise let in.
std::optional<std::string> outside_exactly(const graph::InputType& t, const json& j) {
    const long double exact = j.is_number_unsigned() ? static_cast<long double>(j.get<std::uint64_t>())
                                                     : static_cast<long double>(j.get<std::int64_t>());
    if ((!t.lo || exact >= static_cast<long double>(*t.lo)) && (!t.hi || exact <= static_cast<long double>(*t.hi))) return std::nullopt;
    return fmt::format("{} is outside its range [{}, {}]", j.dump(), t.lo ? fmt::format("{}", *t.lo) : "-inf", t.hi ? fmt::format("{}", *t.hi) : "inf");
}

}  // namespace

std::optional<std::string> outside_declared(const Program& p, const graph::InputType& t, const Value& v,
                                            const std::string& path) {
    using Kind = InputType::Kind;
    switch (t.kind) {
        case Kind::number:
        case Kind::integer:
            if (!v.is_numeric()) return std::nullopt;
            if (auto why = outside(t, v.as_double(), v.kind == graph::Kind::integer ? std::optional(v.integer) : std::nullopt))
                return fmt::format("{}: {}", path, *why);
            return std::nullopt;
        case Kind::record:
        case Kind::list:
            if (!v.items) return std::nullopt;
            for (std::size_t i = 0; i < v.items->size(); ++i) {
                const InputType& part = t.kind == Kind::list ? t.parts.at(0) : t.parts.at(i);
                const std::string at = t.kind == Kind::list ? fmt::format("{}[{}]", path, i) : fmt::format("{}.{}", path, p.records[t.ref].fields.at(i));
                if (auto why = outside_declared(p, part, (*v.items)[i], at)) return why;
            }
            return std::nullopt;
        default: return std::nullopt;
    }
}

namespace {

class Decoder {
public:
    explicit Decoder(const Program& p) : p_(p) {}

    Result<Value> value(const json& j, const InputType& t, const std::string& path) const {
        if (j.is_null()) {
            if (t.optional) return Value::none();
            return Error{fmt::format("{}: expected a value, not null", path)};
        }
        switch (t.kind) {
            case InputType::Kind::number:
                if (!j.is_number()) return Error{fmt::format("{}: expected a number, got {}", path, shown(j))};
                if (!std::isfinite(j.get<double>())) return Error{fmt::format("{}: expected a finite number, got {}", path, shown(j))};
                if (auto why = j.is_number_integer() ? outside_exactly(t, j) : outside(t, j.get<double>()))
                    return Error{fmt::format("{}: {}", path, *why)};
                return Value::of_number(j.get<double>());
            case InputType::Kind::integer:
                // As in JSON Schema, a number with no fractional part is an integer (5.0 is 5).
                // Past 2^53 (and outside the 64 bits) such a number is refused: nlohmann reads an
                // integer literal beyond 64 bits as the nearest double, -9223372036854775809 as −2^63.
                if (j.is_number_float()) {
                    const double x = j.get<double>();
                    if (auto why = integer_problem(x)) return Error{fmt::format("{}: {}", path, *why)};
                    const auto v = static_cast<std::int64_t>(x);
                    if (auto why = outside(t, x, v)) return Error{fmt::format("{}: {}", path, *why)};
                    return Value::of_int(v);
                }
                if (!j.is_number_integer()) return Error{fmt::format("{}: expected an integer, got {}", path, shown(j))};
                // Above 2^63 − 1 get<std::int64_t>() would wrap around to a negative number.
                if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
                    return Error{fmt::format("{}: {} is too large for an integer (at most {})", path, shown(j), INT64_MAX)};
                if (auto why = outside(t, static_cast<double>(j.get<std::int64_t>()), j.get<std::int64_t>()))
                    return Error{fmt::format("{}: {}", path, *why)};
                return Value::of_int(j.get<std::int64_t>());
            case InputType::Kind::boolean:
                if (!j.is_boolean()) return Error{fmt::format("{}: expected true or false, got {}", path, shown(j))};
                return Value::of_bool(j.get<bool>());
            case InputType::Kind::string:
                if (!j.is_string()) return Error{fmt::format("{}: expected a string, got {}", path, shown(j))};
                if (auto why = text_problem(j.get_ref<const std::string&>())) return Error{fmt::format("{}: {}", path, *why)};
                return Value::of_string(j.get<std::string>());
            case InputType::Kind::behaviour: {
                if (j.is_string())
                    if (auto b = p_.behaviour(j.get<std::string>())) return Value::of_behaviour(*b);
                return Error{fmt::format("{}: expected a behaviour ({}), got {}", path, fmt::join(p_.behaviours, ", "), shown(j))};
            }
            case InputType::Kind::enumeration: {
                const graph::EnumDesc& e = p_.enums[t.ref];
                if (j.is_string())
                    if (const auto m = member_named(e, j.get_ref<const std::string&>())) return Value::of_enum(t.ref, *m);
                return Error{fmt::format("{}: expected a {} ({}), got {}", path, e.name, fmt::join(e.members, ", "), shown(j))};
            }
            case InputType::Kind::record: {
                const graph::RecordDesc& r = p_.records[t.ref];
                if (!j.is_object()) return Error{fmt::format("{}: expected a {} object, got {}", path, r.name, shown(j))};
                for (const auto& [key, unused] : j.items())
                    if (std::find(r.fields.begin(), r.fields.end(), key) == r.fields.end())
                        return Error{fmt::format("{}: a {} has no {} (its fields are {})", path, r.name, named("field", cut_short(key)), fmt::join(r.fields, ", "))};
                std::vector<Value> fields;
                for (std::size_t i = 0; i < r.fields.size(); ++i) {
                    if (!j.contains(r.fields[i])) return Error{fmt::format("{}: missing field `{}`", path, r.fields[i])};
                    auto v = value(j.at(r.fields[i]), t.parts[i], path + "." + r.fields[i]);
                    if (!v) return v.error();
                    fields.push_back(std::move(v).value());
                }
                Value record = Value::of_list(std::move(fields), graph::Kind::record);
                record.ref = t.ref;
                return record;
            }
            case InputType::Kind::list: {
                if (!j.is_array()) return Error{fmt::format("{}: expected a list, got {}", path, shown(j))};
                std::vector<Value> items;
                for (std::size_t i = 0; i < j.size(); ++i) {
                    auto v = value(j[i], t.parts[0], fmt::format("{}[{}]", path, i));
                    if (!v) return v.error();
                    items.push_back(std::move(v).value());
                }
                return Value::of_list(std::move(items));
            }
        }
        return Error{fmt::format("{}: unsupported input type", path)};
    }

private:
    const Program& p_;
};

}  // namespace

Result<std::vector<double>> character_traits(const Program& program, const std::string& name) {
    if (const governor::CharacterDesc* c = program.character(name)) return c->traits;
    std::vector<std::string> names;
    for (const auto& c : program.characters) names.push_back(c.name);
    return Error{names.empty() ? fmt::format("there is no {}: the policy declares none", named("character", cut_short(name)))
                               : fmt::format("there is no {}; the policy has {}", named("character", cut_short(name)), fmt::join(names, ", "))};
}

namespace {

// The schema of one input type; enums and records are defined once, in `defs`. It says exactly
// what Decoder::value accepts.
class SchemaWriter {
public:
    SchemaWriter(const Program& p, nlohmann::ordered_json& defs) : p_(p), defs_(defs) {}

    nlohmann::ordered_json type(const InputType& t) {
        nlohmann::ordered_json s = plain(t);
        if (!t.optional) return s;
        return {{"anyOf", nlohmann::ordered_json::array({std::move(s), {{"type", "null"}}})}};
    }

private:
    const Program& p_;
    nlohmann::ordered_json& defs_;

    nlohmann::ordered_json plain(const InputType& t) {
        nlohmann::ordered_json s;
        switch (t.kind) {
            case InputType::Kind::number:
                s["type"] = "number";
                bounds(s, t);
                return s;
            case InputType::Kind::integer:
                s["type"] = "integer";
                // The decoder's integers are 64-bit.
                // Integer bounds: the integers of the declared range, exactly.
                s["minimum"] = t.int_lo.value_or(INT64_MIN);
                s["maximum"] = t.int_hi.value_or(INT64_MAX);
                return s;
            case InputType::Kind::boolean: return {{"type", "boolean"}};
            case InputType::Kind::string: return {{"type", "string"}};
            case InputType::Kind::behaviour: return {{"enum", p_.behaviours}};
            case InputType::Kind::enumeration: {
                const graph::EnumDesc& e = p_.enums[t.ref];
                if (!defs_.contains(e.name)) {
                    // A member's name or its label: both decode.
                    defs_[e.name] = {{"description", fmt::format("a {}: a member's name or label", e.name)}, {"enum", member_spellings(e)}};
                }
                return {{"$ref", "#/$defs/" + e.name}};
            }
            case InputType::Kind::record: {
                const graph::RecordDesc& r = p_.records[t.ref];
                if (!defs_.contains(r.name)) {
                    defs_[r.name] = nullptr;   // reserved before its fields: a field may name another record
                    nlohmann::ordered_json properties = nlohmann::ordered_json::object();
                    for (std::size_t i = 0; i < r.fields.size(); ++i) properties[r.fields[i]] = type(t.parts[i]);
                    defs_[r.name] = {{"type", "object"}, {"properties", std::move(properties)}, {"required", r.fields},
                                     {"additionalProperties", false}};
                }
                return {{"$ref", "#/$defs/" + r.name}};
            }
            case InputType::Kind::list: return {{"type", "array"}, {"items", type(t.parts[0])}};
        }
        return s;
    }

    static void bounds(nlohmann::ordered_json& s, const InputType& t) {
        if (t.lo) s["minimum"] = *t.lo;
        if (t.hi) s["maximum"] = *t.hi;
    }
};

}  // namespace

nlohmann::ordered_json request_schema(const Program& program) {
    using ojson = nlohmann::ordered_json;
    ojson defs = ojson::object();
    SchemaWriter writer(program, defs);

    ojson traits = ojson::object();
    std::vector<std::string> trait_names;
    for (const graph::TraitDesc& t : program.traits) {
        if (t.enumeration) {   // a level, by its label or its member's name, as an enum input
            traits[t.name] = {{"enum", member_spellings(program.enums[*t.enumeration])}};
        } else {
            traits[t.name] = {{"type", "number"}, {"minimum", t.lo}, {"maximum", t.hi}};
        }
        trait_names.push_back(t.name);
    }
    ojson by_traits = {{"description", "a character given by its trait values"}, {"type", "object"}, {"properties", traits},
                       {"required", trait_names}, {"additionalProperties", false}};
    std::vector<std::string> characters;
    for (const governor::CharacterDesc& c : program.characters) characters.push_back(c.name);
    ojson character = by_traits;
    if (!characters.empty())
        character = {{"anyOf", ojson::array({{{"description", "a character of the policy, by name"}, {"enum", characters}}, by_traits})}};

    ojson inputs = ojson::object();
    std::vector<std::string> input_names;
    for (const graph::InputDesc& in : program.inputs) {
        ojson s = writer.type(in.type);
        if (!in.doc.empty()) {
            ojson described = {{"description", in.doc}};
            described.update(s);
            s = std::move(described);
        }
        inputs[in.name] = std::move(s);
        input_names.push_back(in.name);
    }

    ojson schema = {
        {"$schema", "https://json-schema.org/draft/2020-12/schema"},
        {"title", "a decision request"},
        {"description", "what `ethos decide --input` and the `decide` request of `ethos serve` accept: the character, the candidate behaviours in the robot's order, and a value for every input"},
        {"type", "object"},
        {"properties",
         {{"character", character},
          {"candidates", {{"description", "the candidate behaviours, in the robot's order"}, {"type", "array"}, {"minItems", 1},
                          {"uniqueItems", true}, {"items", {{"enum", program.behaviours}}}}},
          {"blackboard", {{"type", "object"}, {"properties", inputs}, {"required", input_names}, {"additionalProperties", false}}}}},
        {"required", {"character", "candidates", "blackboard"}},
        {"additionalProperties", false},
    };
    if (!defs.empty()) schema["$defs"] = std::move(defs);
    return schema;
}

std::optional<std::string> repeated_candidate(const Program& program, const std::vector<std::uint32_t>& before, std::uint32_t behaviour) {
    const auto it = std::find(before.begin(), before.end(), behaviour);
    if (it == before.end()) return std::nullopt;
    const std::string name = behaviour < program.behaviours.size() ? program.behaviours[behaviour] : fmt::format("#{}", behaviour);
    return fmt::format("candidates[{}]: `{}` is already candidates[{}]; a behaviour is a candidate only once", before.size(), name,
                       it - before.begin());
}

Result<Request> decode_request(const Program& program, const json& j, const std::string& character_override) {
    if (!j.is_object()) return Error{"expected a JSON object with \"character\", \"candidates\" and \"blackboard\""};
    for (const auto& [key, unused] : j.items())
        if (key != "character" && key != "candidates" && key != "blackboard")
            return Error{fmt::format("unknown key \"{}\"; expected \"character\", \"candidates\" and \"blackboard\"", cut_short(key))};
    Request r;
    // The character: a name, an object of trait values, or the command line's.
    if (!character_override.empty()) {
        auto t = character_traits(program, character_override);
        if (!t) return t.error();
        r.traits = std::move(t).value();
        r.character = character_override;
    } else if (j.contains("character") && j["character"].is_string()) {
        auto t = character_traits(program, j["character"].get<std::string>());
        if (!t) return Error{"character: " + t.error().message};
        r.traits = std::move(t).value();
        r.character = j["character"].get<std::string>();
    } else if (j.contains("character") && j["character"].is_object()) {
        r.character = "custom";
        for (const graph::TraitDesc& t : program.traits) {
            const json& c = j["character"];
            if (t.enumeration) {   // an enum trait: a level, by its label or its member's name
                if (!c.contains(t.name))
                    return Error{fmt::format("character: expected a level ({}) for trait `{}`", trait_levels_text(t), t.name)};
                const std::optional<std::uint32_t> level =
                    c[t.name].is_string() ? trait_level(program, t, c[t.name].get<std::string>()) : std::nullopt;
                if (!level)
                    return Error{fmt::format("character.{}: expected a level of this enum trait ({}), got {}", t.name, trait_levels_text(t),
                                             shown(c[t.name]))};
                r.traits.push_back(*level);
                continue;
            }
            if (!c.contains(t.name)) return Error{fmt::format("character: expected a number for trait `{}`", t.name)};
            if (!c[t.name].is_number()) return Error{fmt::format("character.{}: expected a number, got {}", t.name, shown(c[t.name]))};
            const double v = c[t.name].get<double>();
            if (auto why = trait_problem(t, v)) return Error{fmt::format("character.{}: {}", t.name, *why)};
            r.traits.push_back(v);
        }
        for (const auto& item : j["character"].items()) {
            const std::string key = item.key();
            if (std::none_of(program.traits.begin(), program.traits.end(), [&](const auto& t) { return t.name == key; }))
                return Error{fmt::format("character: there is no {}", named("trait", cut_short(key)))};
        }
    } else {
        return Error{"character: expected a character's name or an object of trait values"};
    }
    if (!j.contains("candidates") || !j["candidates"].is_array() || j["candidates"].empty())
        return Error{"candidates: expected a non-empty list of behaviours, in the robot's order"};
    for (std::size_t i = 0; i < j["candidates"].size(); ++i) {
        const json& c = j["candidates"][i];
        std::optional<std::uint32_t> b = c.is_string() ? program.behaviour(c.get<std::string>()) : std::nullopt;
        if (!b)
            return Error{fmt::format("candidates[{}]: expected a behaviour ({}), got {}", i, fmt::join(program.behaviours, ", "), shown(c))};
        if (auto why = repeated_candidate(program, r.candidates, *b)) return Error{*why};
        r.candidates.push_back(*b);
    }
    if (!j.contains("blackboard") || !j["blackboard"].is_object()) return Error{"blackboard: expected an object with the inputs"};
    const json& bb = j["blackboard"];
    for (const auto& item : bb.items()) {
        const std::string key = item.key();
        if (std::none_of(program.inputs.begin(), program.inputs.end(), [&](const auto& in) { return in.name == key; }))
            return Error{fmt::format("blackboard: the policy has no {}", named("input", cut_short(key)))};
    }
    Decoder decoder(program);
    for (const graph::InputDesc& in : program.inputs) {
        if (!bb.contains(in.name)) return Error{fmt::format("blackboard: missing input `{}`", in.name)};
        auto v = decoder.value(bb[in.name], in.type, "blackboard." + in.name);
        if (!v) return v.error();
        r.blackboard.push_back(std::move(v).value());
    }
    return r;
}

}  // namespace ethos::governor
