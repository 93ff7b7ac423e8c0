#include "engine/scenario/settings.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/governor/request.hpp"
#include "engine/graph/format.hpp"
#include "engine/numerics/python_random.hpp"

namespace ethos::scenario {

using graph::InputType;
using graph::Value;

namespace {

constexpr std::int64_t max_steps = 1'000'000;

std::string trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return std::string(s);
}

std::optional<std::int64_t> parse_int(const std::string& s) {
    std::int64_t v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

std::optional<double> parse_number(const std::string& s) {
    double v = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::string type_name(const InputType& t, const governor::Program& p) {
    std::string base;
    switch (t.kind) {
        case InputType::Kind::number: base = "a number"; break;
        case InputType::Kind::integer: base = "an integer"; break;
        case InputType::Kind::boolean: base = "true or false"; break;
        case InputType::Kind::string: base = "a string"; break;
        case InputType::Kind::enumeration: base = fmt::format("one of {}", fmt::join(p.enums[t.ref].members, ", ")); break;
        case InputType::Kind::behaviour: base = "a behaviour"; break;
        case InputType::Kind::record: base = fmt::format("a {} record", p.records[t.ref].name); break;
        case InputType::Kind::list: base = fmt::format("a list of {}", type_name(t.parts[0], p)); break;
    }
    return t.optional ? base + " or none" : base;
}

// A member as the command line writes it, `member` or `Enum.member`: the member's part.
std::string_view unqualified(std::string_view text, const graph::EnumDesc& e) {
    if (text.size() > e.name.size() && text.starts_with(e.name) && text[e.name.size()] == '.') return text.substr(e.name.size() + 1);
    return text;
}

Result<Value> parse_value(const std::string& text, const InputType& t, const governor::Program& p) {
    if (t.optional && text == "none") return Value::none();
    auto wrong = [&]() -> Result<Value> { return Error{fmt::format("expected {}, not `{}`", type_name(t, p), text)}; };
    switch (t.kind) {
        case InputType::Kind::number: {
            auto v = parse_number(text);
            return v ? Result<Value>(Value::of_number(*v)) : wrong();
        }
        case InputType::Kind::integer: {
            auto v = parse_int(text);
            if (!v && !text.empty() && text.find_first_not_of("0123456789", text[0] == '-' ? 1 : 0) == std::string::npos && text != "-")
                return Error{fmt::format("expected an integer of 64 bits, from {} to {}, not `{}`", INT64_MIN, INT64_MAX, text)};
            return v ? Result<Value>(Value::of_int(*v)) : wrong();
        }
        case InputType::Kind::boolean:
            if (text == "true" || text == "false") return Value::of_bool(text == "true");
            return wrong();
        case InputType::Kind::string:
            if (auto why = governor::text_problem(text)) return Error{*why};   // as a blackboard's or a request's string
            return Value::of_string(text);
        case InputType::Kind::enumeration: {
            const graph::EnumDesc& e = p.enums[t.ref];
            const std::string_view member = unqualified(text, e);
            for (std::uint32_t m = 0; m < e.members.size(); ++m)
                if (e.members[m] == member) return Value::of_enum(t.ref, m);
            return wrong();
        }
        case InputType::Kind::behaviour:
            if (auto b = p.behaviour(text)) return Value::of_behaviour(*b);
            return wrong();
        case InputType::Kind::record:
            return Error{fmt::format("a {} record cannot be given on the command line", p.records[t.ref].name)};
        case InputType::Kind::list: {
            // `[a, b]` or `a,b`; `[]` is the empty list.
            std::string inner = trim(text);
            if (inner.starts_with("[") && inner.ends_with("]")) inner = trim(std::string_view(inner).substr(1, inner.size() - 2));
            std::vector<Value> items;
            if (!inner.empty()) {
                std::size_t start = 0;
                while (true) {
                    const std::size_t comma = inner.find(',', start);
                    const std::string item = trim(std::string_view(inner).substr(start, comma == std::string::npos ? std::string::npos : comma - start));
                    auto v = parse_value(item, t.parts[0], p);
                    if (!v) return Error{fmt::format("in the list: {}", v.error().message)};
                    items.push_back(std::move(v).value());
                    if (comma == std::string::npos) break;
                    start = comma + 1;
                }
            }
            return Value::of_list(std::move(items));
        }
    }
    return wrong();
}

std::string number_text(double x) { return graph::python_repr(x); }

}  // namespace

Result<bool> apply_set(const scenario::RunProgram& run, const governor::Program& p, Setup& setup, const std::string& assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        return Error{"expected NAME=VALUE, e.g. --set hour=22"};
    const std::string name = trim(std::string_view(assignment).substr(0, eq));
    const std::string text = trim(std::string_view(assignment).substr(eq + 1));
    const scenario::WorldProgram& w = run.worlds[run.scenarios[setup.scenario].world];
    for (std::size_t i = 0; i < w.params.size(); ++i) {
        const scenario::ParamDesc& param = w.params[i];
        if (param.name != name) continue;
        auto v = parse_value(text, param.type, p);
        if (!v) return Error{fmt::format("param `{}` {}", name, v.error().message)};
        const auto integer = v->kind == graph::Kind::integer ? std::optional(v->integer) : std::nullopt;
        if (v->is_numeric() && governor::outside(param.type, v->as_double(), integer)) {
            const InputType& t = param.type;
            const bool exact = t.int_lo && t.int_hi;   // an int's range, as written
            return Error{fmt::format("param `{}` must be in [{}, {}]", name,
                                     exact ? std::to_string(*t.int_lo) : number_text(t.lo.value_or(-INFINITY)),
                                     exact ? std::to_string(*t.int_hi) : number_text(t.hi.value_or(INFINITY)))};
        }
        setup.params[i] = std::move(v).value();
        return true;
    }
    for (std::size_t i = 0; i < p.traits.size(); ++i) {
        const graph::TraitDesc& trait = p.traits[i];
        if (trait.name != name) continue;
        if (trait.enumeration) {   // an enum trait: a level, `--set control=shared` or `control=Control.shared`
            const std::string member(unqualified(text, p.enums[*trait.enumeration]));
            const std::optional<std::uint32_t> level = governor::trait_level(p, trait, member);
            if (!level)
                return Error{fmt::format("trait `{}` expected a level ({}), not `{}`", name, governor::trait_levels_text(trait), text)};
            setup.traits[i] = *level;
            setup.character += fmt::format(" with {}={}", name, text);
            return true;
        }
        auto v = parse_number(text);
        if (!v) return Error{fmt::format("trait `{}` expected a number, not `{}`", name, text)};
        if (*v < trait.lo || *v > trait.hi)
            return Error{fmt::format("trait `{}` must be in [{}, {}]", name, number_text(trait.lo), number_text(trait.hi))};
        if (auto why = governor::trait_problem(trait, *v)) return Error{fmt::format("trait `{}`: {}", name, *why)};   // an int trait: whole
        setup.traits[i] = *v;
        setup.character += fmt::format(" with {}={}", name, text);
        return true;
    }
    std::vector<std::string> names;
    for (const scenario::ParamDesc& param : w.params) names.push_back(param.name);
    std::vector<std::string> traits;
    for (const graph::TraitDesc& t : p.traits) traits.push_back(t.name);
    return Error{fmt::format("`{}` is neither a param of world `{}` ({}) nor a trait ({})", name, w.name,
                             names.empty() ? "it has none" : fmt::format("{}", fmt::join(names, ", ")),
                             traits.empty() ? "there are none" : fmt::format("{}", fmt::join(traits, ", ")))};
}

Result<std::int64_t> parse_steps(const std::string& text) {
    auto v = parse_int(trim(text));
    if (!v || *v < 1 || *v > max_steps)
        return Error{fmt::format("expected a whole number of steps from 1 to {}", max_steps)};
    return *v;
}

Result<std::string> parse_seed(const std::string& text) {
    const std::string t(trim(text));
    if (!num::seed_key(t))
        return Error{num::seed_expected()};
    return t;
}

}  // namespace ethos::scenario
