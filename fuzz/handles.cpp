// Fuzz target: the public API's handles as a careless or hostile embedder holds them. Handles are
// plain structs (include/ethos/ethos.hpp): a caller can change any field of an Input, a Member, a
// Behaviour or a Character before handing it back. With policies/facility.policy loaded once, a
// FuzzedDataProvider reads a program of operations: resolve a real handle, corrupt one of its
// fields (edge values: 0, 1, its true value ± 1, 2^31, 2^32 − 1), set a value of any kind through
// it (numbers at the edges, NaN, strings with invalid UTF-8 and NUL bytes, lists of any length,
// members of any enumeration), clear it, copy or move the blackboard, check it, and decide with
// candidates and characters that may be foreign, out of range or of the wrong shape. Every call
// must come back as a value (ok or an error that says why): an exception, a crash or a sanitizer
// report is a finding, and so is a decision that does not rate every candidate or recommends one
// it does not have.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common.hpp"

namespace {

using namespace ethos;

// The policy and the handles a well-behaved embedder would resolve, once.
struct World {
    Policy policy;
    std::vector<Input> inputs;            // every input and every field of a record, resolved
    std::vector<Member> members;          // every member of every enumeration input
    std::vector<Behaviour> behaviours;
    std::vector<Character> characters;

    explicit World(Policy p) : policy(std::move(p)) {
        std::vector<std::string> paths = policy.inputs();
        for (const char* field : {"reminder.state", "reminder.time", "reminder.medicine", "reminder.followups", "reminder.snoozes"})
            paths.emplace_back(field);
        for (const std::string& path : paths)
            if (Result<Input> in = policy.input(path); in.ok()) inputs.push_back(in.value());
        for (const Input& in : inputs) {
            if (in.enumeration == Input::none) continue;
            // Members by index: a name the policy does not have fails, which ends the search.
            for (const char* name : {"issued", "snoozed", "acknowledged", "completed", "med_a", "med_b", "med_c", "SNOOZE",
                                     "ACKNOWLEDGE", "day", "night"})
                if (Result<Member> m = policy.member(in, name); m.ok()) members.push_back(m.value());
        }
        for (const std::string& b : policy.behaviours())
            if (Result<Behaviour> h = policy.behaviour(b); h.ok()) behaviours.push_back(h.value());
        for (const std::string& c : policy.characters())
            if (Result<Character> h = policy.character(c); h.ok()) characters.push_back(h.value());
        if (inputs.empty() || members.empty() || behaviours.empty() || characters.empty()) fuzz::finding("the facility policy's handles do not resolve");
    }
};

World& world() {
    static World w(fuzz::load_policy(fuzz::source_dir() / "policies" / "facility.policy"));
    return w;
}

std::uint32_t edge_u32(FuzzedDataProvider& in, std::uint32_t truth) {
    switch (in.ConsumeIntegralInRange<int>(0, 7)) {
        case 0: return 0;
        case 1: return 1;
        case 2: return truth + 1;
        case 3: return truth - 1;
        case 4: return 1u << 31;
        case 5: return std::numeric_limits<std::uint32_t>::max();
        case 6: return std::numeric_limits<std::uint32_t>::max() - 1;
        default: return in.ConsumeIntegral<std::uint32_t>();
    }
}

double edge_double(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange<int>(0, 7)) {
        case 0: return std::numeric_limits<double>::quiet_NaN();
        case 1: return std::numeric_limits<double>::infinity();
        case 2: return -std::numeric_limits<double>::infinity();
        case 3: return std::numeric_limits<double>::max();
        case 4: return -0.0;
        case 5: return std::numeric_limits<double>::denorm_min();
        default: return in.ConsumeFloatingPoint<double>();
    }
}

std::int64_t edge_int(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange<int>(0, 4)) {
        case 0: return std::numeric_limits<std::int64_t>::min();
        case 1: return std::numeric_limits<std::int64_t>::max();
        case 2: return -1;
        default: return in.ConsumeIntegralInRange<std::int64_t>(-100, 100);
    }
}

// One field of an Input changed, as a caller's bug or a hostile one would.
void corrupt(FuzzedDataProvider& in, Input& h) {
    switch (in.ConsumeIntegralInRange<int>(0, 9)) {
        case 0: h.input = edge_u32(in, h.input); break;
        case 1: h.leaf = edge_u32(in, h.leaf); break;
        case 2: h.leaves = edge_u32(in, h.leaves); break;
        case 3: h.enumeration = edge_u32(in, h.enumeration); break;
        case 4: h.depth = in.ConsumeIntegral<std::uint8_t>(); break;
        case 5: h.path[in.ConsumeIntegralInRange<int>(0, 5)] = in.ConsumeIntegral<std::uint16_t>(); break;
        case 6: h.type = static_cast<Input::Type>(in.ConsumeIntegralInRange<int>(0, 9)); break;
        case 7: h.optional = !h.optional; break;
        case 8: h.policy = in.ConsumeBool() ? nullptr : &h; break;
        default: break;
    }
}

Member some_member(FuzzedDataProvider& in) {
    Member m = world().members[in.ConsumeIntegralInRange<std::size_t>(0, world().members.size() - 1)];
    if (in.ConsumeBool()) {
        switch (in.ConsumeIntegralInRange<int>(0, 2)) {
            case 0: m.enumeration = edge_u32(in, m.enumeration); break;
            case 1: m.index = edge_u32(in, m.index); break;
            default: m.policy = in.ConsumeBool() ? nullptr : &m; break;
        }
    }
    return m;
}

Behaviour some_behaviour(FuzzedDataProvider& in) {
    Behaviour b = world().behaviours[in.ConsumeIntegralInRange<std::size_t>(0, world().behaviours.size() - 1)];
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0) b.index = edge_u32(in, b.index);
    return b;
}

Character some_character(FuzzedDataProvider& in) {
    Character c = world().characters[in.ConsumeIntegralInRange<std::size_t>(0, world().characters.size() - 1)];
    switch (in.ConsumeIntegralInRange<int>(0, 4)) {
        case 0: if (!c.traits.empty()) c.traits[in.ConsumeIntegralInRange<std::size_t>(0, c.traits.size() - 1)] = edge_double(in); break;
        case 1: c.traits.resize(in.ConsumeIntegralInRange<std::size_t>(0, 6), 5.0); break;
        case 2: {   // through the checked constructor, which must refuse what is out of range
            std::vector<double> traits(in.ConsumeIntegralInRange<std::size_t>(0, 5));
            for (double& t : traits) t = in.ConsumeBool() ? edge_double(in) : in.ConsumeFloatingPointInRange<double>(-1.0, 11.0);
            if (Result<Character> made = world().policy.character(traits); made.ok()) c = made.value();
            break;
        }
        default: break;
    }
    return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    World& w = world();
    std::optional<Blackboard> bb;
    bb.emplace(w.policy);
    Decider decider(w.policy);
    Input at = w.inputs.front();
    for (int op = 0; op < 64 && in.remaining_bytes() > 0; ++op) {
        switch (in.ConsumeIntegralInRange<int>(0, 15)) {
            case 0: at = w.inputs[in.ConsumeIntegralInRange<std::size_t>(0, w.inputs.size() - 1)]; break;
            case 1: corrupt(in, at); break;
            case 2: (void)bb->set(at, edge_double(in)); break;
            case 3: (void)bb->set(at, edge_int(in)); break;
            case 4: (void)bb->set(at, in.ConsumeBool()); break;
            case 5: (void)bb->set(at, std::string_view(in.ConsumeRandomLengthString(64))); break;
            case 6: (void)bb->set(at, some_member(in)); break;
            case 7: (void)bb->set(at, some_behaviour(in)); break;
            case 8: {
                std::vector<double> values(in.ConsumeIntegralInRange<std::size_t>(0, 40));
                for (double& v : values) v = edge_double(in);
                (void)bb->set(at, std::span<const double>(values));
                break;
            }
            case 9: {
                std::vector<std::int64_t> values(in.ConsumeIntegralInRange<std::size_t>(0, 40));
                for (std::int64_t& v : values) v = edge_int(in);
                (void)bb->set(at, std::span<const std::int64_t>(values));
                break;
            }
            case 10: {
                std::vector<Member> values(in.ConsumeIntegralInRange<std::size_t>(0, 40));
                for (Member& v : values) v = some_member(in);
                (void)bb->set(at, std::span<const Member>(values));
                break;
            }
            case 11: (void)bb->clear(at); break;
            case 12: {
                Blackboard copy(*bb);
                if (in.ConsumeBool()) bb.emplace(std::move(copy));
                break;
            }
            case 13: (void)w.policy.input(in.ConsumeRandomLengthString(40)); break;
            case 14: (void)w.policy.member(at, in.ConsumeRandomLengthString(20)); break;
            default: {
                std::vector<Behaviour> candidates(in.ConsumeIntegralInRange<std::size_t>(0, 8));
                for (Behaviour& b : candidates) b = some_behaviour(in);
                const Character c = some_character(in);
                const bool complete = bb->complete().ok();
                const Status s = decider.decide(*bb, candidates, c);
                if (!s.ok()) {
                    if (s.error().message.empty()) fuzz::finding("decide refused without saying why");
                    break;
                }
                if (!complete) fuzz::finding("decide accepted an incomplete blackboard");
                const Decision& d = decider.decision();
                if (d.size() != candidates.size()) fuzz::finding("the decision does not rate every candidate");
                if (d.executed() >= d.size()) fuzz::finding("the decision executes a candidate it does not have");
                for (std::uint32_t r : d.recommended())
                    if (r >= d.size()) fuzz::finding("the decision recommends a candidate it does not have");
                for (std::size_t i = 0; i < d.size(); ++i) (void)d.candidate(i).explanation();
                (void)d.text();
                break;
            }
        }
    }
    return 0;
}
