// ethos::Blackboard: values placed through handles, checked against the input's type as the JSON
// decoder checks them, and a record of which slots are set.
#include <fmt/format.h>

#include <cmath>
#include <functional>

#include "api/access.hpp"
#include "engine/governor/request.hpp"

namespace ethos {

using detail::BlackboardData;
using detail::LeafState;
using graph::InputType;
using graph::Value;

namespace {

std::uint32_t leaf_count(const InputType& t) {
    if (t.kind != InputType::Kind::record) return 1;
    std::uint32_t n = 0;
    for (const InputType& part : t.parts) n += leaf_count(part);
    return n;
}

// An optional slot starts as none, which is a value; the others wait to be set.
void initial_states(const InputType& t, std::uint32_t leaf, std::vector<LeafState>& states) {
    if (t.optional || t.kind != InputType::Kind::record) {
        std::fill_n(states.begin() + leaf, leaf_count(t), t.optional ? LeafState::set : LeafState::unset);
        return;
    }
    for (const InputType& part : t.parts) {
        initial_states(part, leaf, states);
        leaf += leaf_count(part);
    }
}

// Writes `v` at the handle's place below `slot` (of type `t`, first leaf `leaf`), creating the
// records on the way: a record that was none gets every field unset.
void put(Value& slot, const InputType& t, const Input& at, std::uint8_t depth, std::uint32_t leaf, Value v,
         std::vector<LeafState>& states) {
    if (depth == at.depth) {
        slot = std::move(v);
        return;
    }
    if (slot.kind != graph::Kind::record) {
        slot = Value::of_list(std::vector<Value>(t.parts.size()), graph::Kind::record);
        slot.ref = t.ref;
        for (std::uint32_t i = 0, l = leaf; i < t.parts.size(); l += leaf_count(t.parts[i]), ++i) initial_states(t.parts[i], l, states);
    }
    auto items = std::make_shared<std::vector<Value>>(*slot.items);   // records are shared values: copy, then write
    const std::uint16_t f = at.path[depth];
    for (std::uint16_t i = 0; i < f; ++i) leaf += leaf_count(t.parts[i]);
    put((*items)[f], t.parts[f], at, static_cast<std::uint8_t>(depth + 1), leaf, std::move(v), states);
    slot.items = std::move(items);
}

const char* kind_text(const InputType& t) {
    switch (t.kind) {
        case InputType::Kind::number: return "a number";
        case InputType::Kind::integer: return "an int";
        case InputType::Kind::boolean: return "a bool";
        case InputType::Kind::string: return "a string";
        case InputType::Kind::enumeration: return "an enumeration member";
        case InputType::Kind::behaviour: return "a behaviour";
        case InputType::Kind::record: return "a record";
        case InputType::Kind::list: return "a list";
    }
    return "a value";
}

}  // namespace

Blackboard::Blackboard(const Policy& policy) : data_(std::make_unique<BlackboardData>()) {
    data_->policy = detail::Access::data(policy);
    const detail::PolicyData& p = *data_->policy;
    data_->values.resize(p.program().inputs.size());
    data_->leaves.resize(p.leaves.size());
    for (std::size_t i = 0; i < p.program().inputs.size(); ++i) initial_states(p.program().inputs[i].type, p.first_leaf[i], data_->leaves);
}

Blackboard::~Blackboard() = default;
Blackboard::Blackboard(const Blackboard& other) : data_(std::make_unique<BlackboardData>(*other.data_)) {}
Blackboard::Blackboard(Blackboard&&) noexcept = default;
Blackboard& Blackboard::operator=(const Blackboard& other) {
    if (this != &other) *data_ = *other.data_;
    return *this;
}
Blackboard& Blackboard::operator=(Blackboard&&) noexcept = default;

namespace {

// Checks the handle against this blackboard's policy and places the value, or refuses it.
Status place(BlackboardData& d, const Input& at, const std::function<Result<Value>(const InputType&)>& make) {
    const detail::PolicyData& p = *d.policy;
    // Every field of the handle is checked before any is used: `input`, `path` and `depth` index
    // the program, `leaf` and `leaves` the blackboard's slots.
    auto resolved = detail::resolve(p, at);
    if (!resolved) return Error{"blackboard: " + resolved.error().message};
    const InputType& t = *resolved.value();
    auto v = make(t);
    if (!v) {
        std::fill_n(d.leaves.begin() + at.leaf, at.leaves, LeafState::refused);
        return Error{fmt::format("blackboard.{}: {}", detail::path_of(p.program(), at), v.error().message)};
    }
    put(d.values[at.input], p.program().inputs[at.input].type, at, 0, p.first_leaf[at.input], std::move(v).value(), d.leaves);
    std::fill_n(d.leaves.begin() + at.leaf, at.leaves, LeafState::set);
    return {};
}

// A number or integer inside the input's declared range, or why not.
Result<Value> in_range(const InputType& t, Value v) {
    const auto integer = v.kind == graph::Kind::integer ? std::optional<std::int64_t>(v.integer) : std::nullopt;
    if (auto why = governor::outside(t, v.as_double(), integer)) return Error{*why};
    return v;
}

// Why `m` is not a member of the enumeration `t` expects (which may be no enumeration), or none.
// Two modules may declare enumerations of one name: then where each is declared tells them apart.
std::optional<Error> member_problem(const InputType& t, const detail::PolicyData& d, Member m);

Error expected(const InputType& t, const governor::Program& p, std::string_view got) {
    std::string what = kind_text(t);
    if (t.kind == InputType::Kind::enumeration) what = fmt::format("a {}", p.enums[t.ref].name);
    if (t.kind == InputType::Kind::record) what = fmt::format("a {} (set its fields)", p.records[t.ref].name);
    return Error{fmt::format("expected {}, got {}", what, got)};
}

std::optional<Error> member_problem(const InputType& t, const detail::PolicyData& d, Member m) {
    const governor::Program& p = d.program();
    if (m.policy != &d) return Error{"the member was resolved by another policy (or by none)"};
    if (m.enumeration >= p.enums.size())
        return Error{fmt::format("the member handle is corrupt: its `enumeration` is {}, but the policy has {} enumerations", m.enumeration,
                                 p.enums.size())};
    const graph::EnumDesc& e = p.enums[m.enumeration];
    if (m.index >= e.members.size())
        return Error{fmt::format("the member handle is corrupt: its `index` is {}, but {} has {} members", m.index, e.name, e.members.size())};
    if (t.kind == InputType::Kind::enumeration && t.ref == m.enumeration) return std::nullopt;
    if (t.kind == InputType::Kind::enumeration && p.enums[t.ref].name == e.name)
        return expected(t, p,
                        fmt::format("`{}`, a member of the other enumeration named {} (declared at {}; this input's is declared at {})",
                                    e.members[m.index], e.name, d.sources->position(e.range), d.sources->position(p.enums[t.ref].range)));
    return expected(t, p, fmt::format("`{}`, a member of {}", e.members[m.index], e.name));
}

// The value of one bool, string or behaviour for an input (or a list's element) of type t: the
// same for a value and for each element of a list.
Result<Value> bool_value(const InputType& t, const governor::Program& p, bool x) {
    if (t.kind != InputType::Kind::boolean) return expected(t, p, x ? "true" : "false");
    return Value::of_bool(x);
}

Result<Value> string_value(const InputType& t, const governor::Program& p, std::string_view x) {
    if (t.kind != InputType::Kind::string) return expected(t, p, fmt::format("the string \"{}\"", x));
    if (auto why = governor::text_problem(x)) return Error{*why};   // as a request's or a case file's text
    return Value::of_string(std::string(x));
}

Result<Value> behaviour_value(const InputType& t, const governor::Program& p, Behaviour b) {
    if (t.kind != InputType::Kind::behaviour) return expected(t, p, "a behaviour");
    if (b.index >= p.behaviours.size()) return Error{"expected a behaviour of this policy"};
    return Value::of_behaviour(b.index);
}

}  // namespace

Status Blackboard::set(const Input& at, double value) {
    const auto& p = data_->policy->program();
    return place(*data_, at, [&](const InputType& t) -> Result<Value> {
        if (t.kind != InputType::Kind::number) return expected(t, p, fmt::format("the number {}", value));
        if (!std::isfinite(value)) return Error{"expected a finite number"};
        return in_range(t, Value::of_number(value));
    });
}

Status Blackboard::set(const Input& at, std::int64_t value) {
    const auto& p = data_->policy->program();
    return place(*data_, at, [&](const InputType& t) -> Result<Value> {
        if (t.kind == InputType::Kind::integer) return in_range(t, Value::of_int(value));
        if (t.kind == InputType::Kind::number) return in_range(t, Value::of_number(static_cast<double>(value)));
        return expected(t, p, fmt::format("the integer {}", value));
    });
}

Status Blackboard::set(const Input& at, bool value) {
    const auto& p = data_->policy->program();
    return place(*data_, at, [&](const InputType& t) { return bool_value(t, p, value); });
}

Status Blackboard::set(const Input& at, std::string_view value) {
    const auto& p = data_->policy->program();
    return place(*data_, at, [&](const InputType& t) { return string_value(t, p, value); });
}

Status Blackboard::set(const Input& at, Member value) {
    return place(*data_, at, [&](const InputType& t) -> Result<Value> {
        if (auto why = member_problem(t, *data_->policy, value)) return *why;
        return Value::of_enum(value.enumeration, value.index);
    });
}

Status Blackboard::set(const Input& at, Behaviour value) {
    const auto& p = data_->policy->program();
    return place(*data_, at, [&](const InputType& t) { return behaviour_value(t, p, value); });
}

namespace {

template <typename T, typename Make>
Status set_list(BlackboardData& d, const Input& at, std::span<const T> values, const char* element, Make make) {
    const auto& p = d.policy->program();
    return place(d, at, [&](const InputType& t) -> Result<Value> {
        if (t.kind != InputType::Kind::list) return expected(t, p, fmt::format("a list of {}", element));
        std::vector<Value> items;
        items.reserve(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) {
            auto v = make(t.parts[0], values[i]);
            if (!v) return Error{fmt::format("[{}]: {}", i, v.error().message)};
            items.push_back(std::move(v).value());
        }
        return Value::of_list(std::move(items));
    });
}

}  // namespace

Status Blackboard::set(const Input& at, std::span<const double> values) {
    const auto& p = data_->policy->program();
    return set_list(*data_, at, values, "numbers", [&](const InputType& e, double x) -> Result<Value> {
        if (e.kind != InputType::Kind::number) return expected(e, p, "a number");
        if (!std::isfinite(x)) return Error{"expected a finite number"};
        return in_range(e, Value::of_number(x));
    });
}

Status Blackboard::set(const Input& at, std::span<const std::int64_t> values) {
    const auto& p = data_->policy->program();
    return set_list(*data_, at, values, "integers", [&](const InputType& e, std::int64_t x) -> Result<Value> {
        if (e.kind == InputType::Kind::integer) return in_range(e, Value::of_int(x));
        if (e.kind == InputType::Kind::number) return in_range(e, Value::of_number(static_cast<double>(x)));
        return expected(e, p, "an integer");
    });
}

Status Blackboard::set(const Input& at, std::span<const Member> values) {
    return set_list(*data_, at, values, "members", [&](const InputType& e, Member m) -> Result<Value> {
        if (auto why = member_problem(e, *data_->policy, m)) return *why;
        return Value::of_enum(m.enumeration, m.index);
    });
}

Status Blackboard::set(const Input& at, std::span<const bool> values) {
    const auto& p = data_->policy->program();
    return set_list(*data_, at, values, "bools", [&](const InputType& e, bool x) { return bool_value(e, p, x); });
}

Status Blackboard::set(const Input& at, std::span<const std::string_view> values) {
    const auto& p = data_->policy->program();
    return set_list(*data_, at, values, "strings", [&](const InputType& e, std::string_view x) { return string_value(e, p, x); });
}

Status Blackboard::set(const Input& at, std::span<const std::string> values) {
    std::vector<std::string_view> views(values.begin(), values.end());
    return set(at, std::span<const std::string_view>(views));
}

Status Blackboard::set(const Input& at, std::span<const Behaviour> values) {
    const auto& p = data_->policy->program();
    return set_list(*data_, at, values, "behaviours", [&](const InputType& e, Behaviour b) { return behaviour_value(e, p, b); });
}

Status Blackboard::clear(const Input& at) {
    return place(*data_, at, [&](const InputType& t) -> Result<Value> {
        if (!t.optional) return Error{fmt::format("it is not optional: expected {}, got none", kind_text(t))};
        return Value::none();
    });
}

Status Blackboard::complete() const {
    const detail::PolicyData& p = *data_->policy;
    for (std::size_t i = 0; i < data_->leaves.size(); ++i) {
        if (data_->leaves[i] == LeafState::unset)
            return Error{fmt::format("blackboard.{}: no value was set (expected {})", p.leaves[i].path, p.leaves[i].expected)};
        if (data_->leaves[i] == LeafState::refused)
            return Error{fmt::format("blackboard.{}: its last value was refused (expected {})", p.leaves[i].path, p.leaves[i].expected)};
    }
    return {};
}

}  // namespace ethos
