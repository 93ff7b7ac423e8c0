// Inside the facade: what a Policy, a Blackboard and a Decider hold, and the bridge through which
// ethos's own renderers and command line reach the engine's types. Not installed: an embedder
// sees only include/ethos/.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/governor/governor.hpp"
#include "engine/scenario/program.hpp"
#include "engine/scenario/interpreter.hpp"
#include "ethos/ethos.hpp"
#include "ethos/scenarios.hpp"

namespace ethos::detail {

// A scalar slot of the blackboard: an input, or a field (at any depth) of a record input.
struct Leaf {
    std::string path;                   // "door.state"
    std::string expected;               // its type as written ("int?", "DoorState"), for errors
};

struct ScenariosData;
struct RunnerData;

struct PolicyData {
    std::unique_ptr<SourceSet> sources;            // positions in faults and explanations
    std::unique_ptr<governor::Governor> governor;
    std::vector<Leaf> leaves;                      // every input's leaves, input by input
    std::vector<std::uint32_t> first_leaf;         // per input
    std::string digest;                            // Policy::digest

    const governor::Program& program() const { return governor->program(); }
};

enum class LeafState : std::uint8_t { unset, set, refused };

struct BlackboardData {
    std::shared_ptr<const PolicyData> policy;
    std::vector<graph::Value> values;              // aligned with the program's inputs
    std::vector<LeafState> leaves;
};

struct DeciderData {
    std::shared_ptr<const PolicyData> policy;
    Policy handle;                                 // what Decider::policy() returns
    governor::Workspace workspace;
    std::vector<std::uint32_t> candidates;         // behaviour indices of the last decision
    Decision decision;                             // the view handed out

    explicit DeciderData(const Policy& p);
};

struct Access {
    static const std::shared_ptr<const PolicyData>& data(const Policy& p) { return p.data_; }
    static Policy make_policy(std::shared_ptr<const PolicyData> data) { return Policy(std::move(data)); }
    static BlackboardData& data(Blackboard& b) { return *b.data_; }
    static const BlackboardData& data(const Blackboard& b) { return *b.data_; }
    static DeciderData& data(Decider& d) { return *d.data_; }
    static const governor::Decision& decision(const Decision& d);
    static governor::Workspace& workspace(Decider& d) { return d.data_->workspace; }
    static const governor::Program& program(const Decision& d) { return d.owner_->policy->program(); }
    static const std::shared_ptr<const ScenariosData>& data(const Scenarios& s);
    static RunnerData& data(Runner& r);
};

}  // namespace ethos::detail

namespace ethos::detail {
// Numbers the blackboard's leaves of a policy just built.
void finish_policy(PolicyData& data);
// What a handle designates: its type, once every field of the handle is checked against what
// the policy itself resolves (a caller may write any of them: Input is a public struct), or an
// Error naming the field that is wrong. Everything that takes an Input calls it first.
Result<const graph::InputType*> resolve(const PolicyData& data, const Input& at);
// Its path ("door.state") and a type as written; for a handle that resolve() accepted.
std::string path_of(const governor::Program& p, const Input& at);
std::string type_text(const governor::Program& p, const graph::InputType& t);
}  // namespace ethos::detail

namespace ethos::detail {

struct ScenariosData {
    std::optional<Policy> policy;                  // its PolicyData owns the sources and the governor
    std::shared_ptr<const PolicyData> policy_data;
    scenario::RunProgram run;                         // everything but the governor program, which the governor holds
    std::unique_ptr<SourceSet> sources;            // when there is no governor
};

struct RunnerData {
    std::shared_ptr<const ScenariosData> scenarios;
    governor::Workspace workspace;
    scenario::Interpreter interpreter;

    explicit RunnerData(std::shared_ptr<const ScenariosData> s)
        : scenarios(std::move(s)), workspace(*scenarios->policy_data->governor), interpreter(scenarios->run, workspace) {}
};

inline const std::shared_ptr<const ScenariosData>& Access::data(const Scenarios& s) { return s.data_; }
inline RunnerData& Access::data(Runner& r) { return *r.data_; }

}  // namespace ethos::detail
