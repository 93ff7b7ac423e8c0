// ethos::Decider and the Decision it fills: the facade over the governor's Workspace.
#include <fmt/format.h>

#include "api/access.hpp"
#include "engine/governor/request.hpp"
#include "engine/numerics/python_random.hpp"
#include "render/decision.hpp"
#include "render/number.hpp"

namespace ethos {

using detail::DeciderData;

detail::DeciderData::DeciderData(const Policy& p) : policy(Access::data(p)), handle(p), workspace(*policy->governor) {
    decision.owner_ = this;
}

Decider::Decider(const Policy& policy) : data_(std::make_unique<DeciderData>(policy)) {}
Decider::~Decider() = default;
Decider::Decider(Decider&&) noexcept = default;
Decider& Decider::operator=(Decider&&) noexcept = default;

const Policy& Decider::policy() const { return data_->handle; }

Status Decider::decide(const Blackboard& blackboard, std::span<const Behaviour> candidates, const Character& character) {
    const detail::BlackboardData& bb = detail::Access::data(blackboard);
    const governor::Program& p = data_->policy->program();
    if (bb.policy != data_->policy) return Error{"the blackboard was made for another policy"};
    if (Status s = blackboard.complete(); !s) return s;
    if (candidates.empty()) return Error{"candidates: expected at least one behaviour, in the robot's order"};
    if (character.traits.size() != p.traits.size())
        return Error{fmt::format("character `{}`: it has {} traits; this policy's characters have {}", character.name, character.traits.size(),
                                 p.traits.size())};
    // Character is a public struct: its values are checked here as Policy::character checks them.
    for (std::size_t i = 0; i < p.traits.size(); ++i)
        if (auto why = governor::trait_problem(p.traits[i], character.traits[i]))
            return Error{fmt::format("character `{}`: trait `{}`: {}", character.name, p.traits[i].name, *why)};
    data_->candidates.clear();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (candidates[i].index >= p.behaviours.size())
            return Error{fmt::format("candidates[{}]: behaviour {} is not one of this policy's {}", i, candidates[i].index, p.behaviours.size())};
        if (auto why = governor::repeated_candidate(p, data_->candidates, candidates[i].index)) return Error{*why};
        data_->candidates.push_back(candidates[i].index);
    }
    data_->workspace.decide(bb.values, data_->candidates, character.traits, governor::Explain::on_request);
    return {};
}

Status Decider::set_seed(std::optional<std::string_view> seed) {
    if (!seed) {
        data_->workspace.set_tie_break_seed(std::nullopt);
        return {};
    }
    auto key = num::seed_key(*seed);
    if (!key)
        return Error{fmt::format("{}, got `{}`", num::seed_expected(), seed->substr(0, 40))};
    data_->workspace.set_tie_break_seed(std::move(key));
    return {};
}

const Decision& Decider::decision() const { return data_->decision; }

const governor::Decision& detail::Access::decision(const Decision& d) { return d.owner_->workspace.decision(); }

namespace {

const governor::CandidateReport& report(const Decision& d, std::size_t i) { return detail::Access::decision(d).candidates.at(i); }

}  // namespace

std::size_t Decision::size() const { return owner_->workspace.decision().candidates.size(); }
Candidate Decision::candidate(std::size_t i) const {
    (void)report(*this, i);   // bounds-checked here, not on every accessor
    return Candidate(this, i);
}
std::span<const std::uint32_t> Decision::recommended() const { return owner_->workspace.decision().recommended; }
std::size_t Decision::executed() const { return owner_->workspace.decision().executed; }
std::optional<Behaviour> Decision::executed_behaviour() const {
    const governor::Decision& d = owner_->workspace.decision();
    if (d.candidates.empty()) return std::nullopt;
    return Behaviour{d.candidates[d.executed].behaviour};
}
std::string_view Decision::tie_break() const { return owner_->workspace.decision().tie_break; }

bool Decision::unfamiliar() const {
    for (const governor::CandidateReport& c : owner_->workspace.decision().candidates)
        if (!c.kb.unfamiliar.empty()) return true;
    return false;
}

std::string Decision::text() const {
    if (empty()) return "";
    for (std::size_t i = 0; i < size(); ++i) owner_->workspace.explain(i);
    return render::decision_text(owner_->workspace.decision(), owner_->policy->program());
}

Behaviour Candidate::behaviour() const { return Behaviour{report(*d_, i_).behaviour}; }
std::string_view Candidate::name() const { return d_->owner_->policy->program().behaviours[report(*d_, i_).behaviour]; }
std::span<const std::int64_t> Candidate::rules_broken() const { return report(*d_, i_).rules_broken; }
std::span<const double> Candidate::utilities() const { return report(*d_, i_).utilities; }
std::optional<double> Candidate::utility(std::size_t i) const {
    const governor::CandidateReport& r = report(*d_, i_);
    if (i < r.utility_absent.size() && r.utility_absent[i]) return std::nullopt;
    return r.utilities.at(i);
}
std::vector<PersonUtility> Candidate::persons(std::size_t i) const {
    const governor::CandidateReport& r = report(*d_, i_);
    (void)r.utilities.at(i);   // as utility(i): an index beyond Policy::values() is out of range
    std::vector<PersonUtility> out;
    for (const governor::PersonUtility& p : governor::persons_of(r, static_cast<std::uint32_t>(i)))
        out.push_back({p.who, p.absent ? std::nullopt : std::optional<double>(p.utility)});
    return out;
}
double Candidate::risk() const { return report(*d_, i_).risk; }
int Candidate::opinion() const { return report(*d_, i_).kb.opinion; }
std::span<const std::string> Candidate::intention() const { return report(*d_, i_).kb.intention; }
std::size_t Candidate::neighbour_count() const { return report(*d_, i_).kb.neighbours.size(); }
Neighbour Candidate::neighbour(std::size_t j) const {
    const kb::Neighbour& n = report(*d_, i_).kb.neighbours.at(j);
    return Neighbour{n.case_id, n.distance, n.weight, n.label, n.intention};
}
std::vector<Unfamiliar> Candidate::unfamiliar() const {
    const governor::CandidateReport& r = report(*d_, i_);
    const governor::Program& p = d_->owner_->policy->program();
    std::vector<Unfamiliar> out;
    auto text = [](const kb::Value& v) {
        if (v.tag == kb::Value::Tag::number) return render::human_number(v.number);
        return v.tag == kb::Value::Tag::text ? v.text : std::string("none");
    };
    for (const kb::Unfamiliar& u : r.kb.unfamiliar) {
        Unfamiliar f;
        f.kind = static_cast<Unfamiliar::Kind>(u.kind);
        if (u.kind != kb::Unfamiliar::Kind::far_case) {
            f.feature = p.knowledge.schema.features[u.feature].name;
            f.value = text(u.value);
        }
        f.low = u.low;
        f.high = u.high;
        if (u.held)
            for (const kb::Value& v : *u.held) f.held.push_back(text(v));
        f.case_id = u.case_id;
        f.distance = u.distance;
        f.threshold = u.threshold;
        f.cases = r.kb.partition_size;
        f.message = render::unfamiliar_text(u, r, p);
        out.push_back(std::move(f));
    }
    return out;
}
std::string_view Candidate::outcome() const { return report(*d_, i_).outcome; }
std::string_view Candidate::branch() const { return report(*d_, i_).branch; }
int Candidate::desirability() const { return report(*d_, i_).desirability > 0 ? 1 : 0; }
double Candidate::desirability_value() const { return report(*d_, i_).desirability; }

namespace {

FieldValue field_value(const graph::Value& v, const governor::Program& p) {
    FieldValue out;
    switch (v.kind) {
        case graph::Kind::integer: out.type = FieldValue::Type::integer; out.integer = v.integer; break;
        case graph::Kind::number: out.type = FieldValue::Type::number; out.number = v.number; break;
        case graph::Kind::boolean: out.type = FieldValue::Type::boolean; out.boolean = v.boolean; break;
        case graph::Kind::string: out.type = FieldValue::Type::string; out.text = v.text; break;
        case graph::Kind::enumeration: out.type = FieldValue::Type::member; out.text = p.enums[v.ref].labels[v.member]; break;
        case graph::Kind::behaviour: out.type = FieldValue::Type::behaviour; out.text = p.behaviours[v.ref]; break;
        case graph::Kind::list:
            out.type = FieldValue::Type::list;
            if (v.items)
                for (const graph::Value& x : *v.items) out.items.push_back(field_value(x, p));
            break;
        default: break;   // none (the checker admits no other kind in a verdict's reported fields)
    }
    return out;
}

}  // namespace

std::vector<Field> Candidate::verdict() const {
    const governor::CandidateReport& r = report(*d_, i_);
    const governor::Program& p = d_->owner_->policy->program();
    std::vector<Field> out;
    for (const auto& [name, v] : r.verdict) out.push_back({name, field_value(v, p)});
    return out;
}
std::optional<std::string> Candidate::fault() const {
    const governor::CandidateReport& r = report(*d_, i_);
    if (!r.fault) return std::nullopt;
    return r.fault->text();
}
const std::string& Candidate::explanation() const { return d_->owner_->workspace.explain(i_); }

}  // namespace ethos
