// The ethical governor: rates every candidate behaviour of one decision with the rules, the
// stakeholder utilities, the knowledge base and the PSRB evaluator (the paper's Algorithm 1, in
// the branch order of SPEC §6), and recommends the most desirable ones. Generic over the
// policy's values; nothing here knows any domain.
//
// Fail safe: when a utility, the risk, a query or the knowledge base fails, the candidate is
// rated from the rules alone (broken → 0, else 1) and its explanation says what failed and where.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph/evaluator.hpp"
#include "engine/governor/program.hpp"
#include "engine/knowledge/retrieval.hpp"

namespace ethos::governor {

// What a candidate's branch and outcome are when a fault left it to the rules alone.
inline constexpr std::string_view rules_only = "rules_only";

struct ValueCheck {
    std::string value;
    double utility = 0;
    bool positive = false;      // compared with T_positive (else T_negative)
    double threshold = 0;
    bool passed = false;        // !(utility < threshold)
};

// A test of a trait-threshold field of the assessment (`assess:` from the character): with a
// number, or with another threshold (trait against trait). Each side is a threshold, by its name
// (EvaluatorDesc::threshold_name), or a number (an empty name); as written, left to right.
struct TraitTest {
    std::string left, right;    // empty: that side is a number
    double left_value = 0, right_value = 0;
    std::string_view op;        // "<", "<=", ">" or ">="
    bool holds = false;
};

// One element of a per-person value's list (`value v for p in people`): who it is and its utility.
struct PersonUtility {
    std::uint32_t value = 0;    // index into Program::values
    std::string who;
    double utility = 0;         // 0 when absent
    bool absent = false;        // the utility gave `none` (a `number?` utility)
};

struct RuntimeFault {
    std::string message;        // what failed, e.g. "the utility of `safety`: the result is inf"
    Range where;                // the expression that failed; file 0 offset 0 when none
    bool located = false;
    std::string at;             // `where` as file:line:col, when located and the sources are known

    std::string text() const { return at.empty() ? message : message + " (at " + at + ")"; }
};

struct CandidateReport {
    std::uint32_t behaviour = 0;
    std::vector<std::int64_t> rules_broken;
    std::vector<double> utilities;               // aligned with governor::Program::values
    double risk = 0;
    // Which of them faulted (and hold 0, which is not a value): a text must not show them as one.
    std::vector<bool> utility_faulted;
    // Which of them are absent: an optional value (a `number?` utility) that gave `none`, its
    // stakeholder not there. They hold 0 too, and the evaluator is told `none`; never a fault.
    std::vector<bool> utility_absent;
    // The per-person values' utilities, value by value, each in its list's order (a per-person
    // value itself holds 0 in utilities and is absent: it has no single utility). persons_of gives
    // one value's.
    std::vector<PersonUtility> persons;
    bool risk_faulted = false;
    std::vector<std::pair<std::string, graph::Value>> recorded;
    // The fields the governor's `assess:` fills, by name, aligned with EvaluatorDesc::assessed.
    std::vector<std::pair<std::string, graph::Value>> assessed;
    kb::Opinion kb;
    std::vector<kb::Value> query;                // the raw query, aligned with the schema's features
    // Members of the evaluator's enums (views into the program), or rules_only.
    std::string_view branch = rules_only;        // its `branch`, or its outcome when it has none
    std::string_view branch_label = rules_only;  // the branch's label (its name when the enum gives none)
    std::string_view outcome = rules_only;
    std::uint32_t outcome_index = 0;             // of the member in the outcome enum
    std::vector<ValueCheck> checks;
    std::vector<graph::ThresholdTest> tests;     // every threshold test the evaluator made, in order
    std::vector<std::string> others;
    std::optional<double> risk_threshold;
    bool risk_checked = false;
    // An int (0 or 1) or a number (finite), as the verdict declares it (desirability_text shows it).
    double desirability = 0;
    // The verdict's other fields, by name, in the record's order (EvaluatorShape::verdict_fields);
    // empty when the evaluator was not applied.
    std::vector<std::pair<std::string, graph::Value>> verdict;
    std::string explanation;
    std::optional<RuntimeFault> fault;           // the evaluator was not applied because of this
    bool by_mode = false;                        // the governor's mode `rules_only` held: the rules alone decided
    // The tests of trait-threshold fields and of two thresholds, in order (the value checks and the
    // risk's are in checks and risk_checked).
    std::vector<TraitTest> trait_tests;
};

struct Decision {
    std::vector<CandidateReport> candidates;
    std::vector<std::uint32_t> recommended;      // indices into candidates
    std::uint32_t executed = 0;                  // index into candidates
    std::string tie_break;                       // single | preferred | first_recommended | stated
    // With `stated`: where the governor's `tie_break:` is (file:line:col, when the sources are known),
    // and what went wrong when it gave no recommended candidate (the first recommended then runs).
    std::string tie_break_at;
    std::optional<RuntimeFault> tie_break_fault;
    // The governor's mode, when it declares `rules_only`: whether it held, and why, as the decision
    // states it ("the rules alone decide: `rules_only` holds (at f:3:15)").
    std::optional<bool> rules_only;
    std::string mode;
};

// The utilities of value `value` of a per-person value, in its list's order (empty for a plain one).
std::span<const PersonUtility> persons_of(const CandidateReport& r, std::uint32_t value);

// A desirability as the language shows it: an int's digits ("1"), a number's Python repr ("0.5", "1.0").
std::string desirability_text(double desirability, const Program& program);

// Whether any candidate is acceptable (a desirability above 0). When none is, every candidate is
// "recommended" at 0 and the executed one is only the tie-break's fallback: reports say so.
inline bool any_acceptable(const Decision& d) {
    for (const CandidateReport& c : d.candidates)
        if (c.desirability > 0) return true;
    return false;
}

// Told what a workspace's decisions reach, for a coverage report (engine/governor/coverage.hpp):
// the branches of the governor's code (graph::BranchSink), each rule broken (its index in
// Program::rules) and each case retrieved as a neighbour (its index in CaseBase::cases).
class CoverageSink : public graph::BranchSink {
public:
    virtual void rule_fired(std::size_t rule) = 0;
    virtual void case_retrieved(std::size_t index) = 0;

protected:
    ~CoverageSink() = default;
};

// What a decision renders of its candidates' explanations: all of them as it rates them (a
// scenario's trace shows them), or none until asked (Workspace::explain).
enum class Explain { all, on_request };

// The immutable half: the compiled program, its case base and retrieval indexes. Every member
// function is const and safe to call from many threads at once; a Governor never moves (the
// workspaces that decide with it point into it).
class Governor {
public:
    // Loads the knowledge base (from `kb_path` when given, else the policy's source). A knowledge
    // base that cannot be loaded does not stop the governor: every decision then comes from the
    // rules alone and says why; `knowledge_error()` tells.
    // `sources` (which must outlive the governor) lets fault explanations name `file:line:col`.
    Governor(Program program, const std::optional<std::string>& kb_path, kb::Method method,
             const SourceSet* sources = nullptr);
    ~Governor();
    Governor(const Governor&) = delete;
    Governor& operator=(const Governor&) = delete;

    const Program& program() const { return program_; }
    const std::optional<std::string>& knowledge_error() const { return kb_error_; }
    const std::string& case_file() const { return kb_path_; }   // the one read (--kb or the policy's)
    // The loaded case base; null after a knowledge error.
    const kb::CaseBase* case_base() const { return case_base_.get(); }
    const SourceSet* sources() const { return sources_; }

private:
    friend class Workspace;
    Program program_;
    const SourceSet* sources_ = nullptr;
    std::unique_ptr<kb::CaseBase> case_base_;
    std::unique_ptr<kb::Retriever> retriever_;
    std::string kb_path_;                       // the case file, as given
    std::optional<std::string> kb_error_;

    RuntimeFault fault_at(graph::NodeId node, std::string message) const;  // with `file:line:col` when known
    std::string no_case_text(const kb::Opinion& op) const;              // the `no_case` of an explanation
    std::string mode_at() const;                                         // " (at file:line:col)" of `rules_only`, when known
    std::string tie_break_at() const;                                    // "file:line:col" of `tie_break`, when known
};

// The per-thread half: the evaluator's caches and the decision it fills, reused from one decision
// to the next. One workspace serves one thread at a time; many may share one Governor, which
// must outlive them. Movable: what it points into is the Governor's, which does not move.
class Workspace {
public:
    explicit Workspace(const Governor& governor);
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

    const Governor& governor() const { return *gov_; }
    const Program& program() const { return gov_->program(); }

    // `candidates` are behaviour indices, in the order the robot proposes them; `traits` are the
    // character's values aligned with program().traits. At least one candidate. The decision is
    // the workspace's own, valid until the next call; the inputs are copied, so that an
    // explanation can be rendered after the caller's have gone.
    const Decision& decide(const std::vector<graph::Value>& blackboard, const std::vector<std::uint32_t>& candidates,
                           const std::vector<double>& traits, Explain explain = Explain::all);
    const Decision& decision() const { return decision_; }
    // The operations the last decision spent, every candidate's rating included.
    std::uint64_t operations() const;
    // The explanation of candidate `i` of the last decision, rendered now if it was not yet.
    const std::string& explain(std::size_t i);
    // Where what the decisions reach is told (none: nowhere, the default); it must outlive its use.
    void set_coverage(CoverageSink* sink);
    // The seed of the stated tie-break's random draws in the decisions that follow, as CPython keys
    // its generator with it (num::seed_key): each decision that evaluates the tie-break draws from a
    // generator seeded afresh with it, so that a decision is reproducible alone. None (the default):
    // a tie-break that draws is a fault, and the first recommended runs.
    void set_tie_break_seed(std::optional<std::vector<std::uint32_t>> key) { tie_seed_ = std::move(key); }

private:
    const Governor* gov_;
    std::unique_ptr<graph::Evaluator> eval_;
    std::vector<graph::Value> blackboard_;
    std::vector<double> traits_;
    Decision decision_;
    std::vector<bool> explained_;              // per candidate of decision_
    kb::Retriever::Scratch kb_scratch_;        // the knowledge base's buffers, reused by every query
    std::vector<CandidateReport> spare_;       // reports of earlier, larger decisions, for their capacity
    CoverageSink* coverage_ = nullptr;
    std::optional<std::vector<std::uint32_t>> tie_seed_;

    void rate(CandidateReport& r, std::uint32_t behaviour, double risk_threshold, const std::optional<RuntimeFault>& decision_fault,
              bool mode_holds);
    // The rules the candidate breaks (a rule that cannot be evaluated counts as broken).
    void check_rules(CandidateReport& r, std::uint32_t behaviour, std::optional<RuntimeFault>& fault);
    // The utilities of per-person value `value`, one per element of its list; false on a fault.
    bool rate_persons(CandidateReport& r, std::uint32_t value, std::optional<RuntimeFault>& fault);
    // The knowledge base's opinion of the candidate's query, unless a fault came first.
    void consult(CandidateReport& r, std::optional<RuntimeFault>& fault);
    // The evaluator's verdict on a candidate whose inputs are all known; a fault when it fails.
    std::optional<RuntimeFault> evaluate(CandidateReport& r, double risk_threshold);
    // What the evaluator is told of a rated candidate: its assessment record.
    graph::Value assessment(const CandidateReport& r);
    // Lists built by the governor, from the evaluator's pool (graph::ListPool).
    template <class Each>
    graph::Value list(Each each, graph::Kind kind = graph::Kind::list, std::uint32_t ref = 0);
    graph::Value integers(const std::vector<std::int64_t>& xs);
    graph::Value strings(const std::vector<std::string>& xs);
    // The evaluator's fault, if any, as "<what> `<name>`: <message> (at file:line:col)"; clears it.
    std::optional<RuntimeFault> take_fault(std::string_view what, std::string_view name = {});
    void explain(CandidateReport& r);
    // The stated tie-break among d's recommended (at least two): the index it picks.
    std::uint32_t stated_tie_break(Decision& d);
};

}  // namespace ethos::governor
