// ethos: an ethical governor for care robots, after Ramanayake & Nallur, "Virtue Ethics For
// Ethically Tunable Robotic Assistants". The API a robot's software stack embeds (docs/api.md):
//
//   Policy      an immutable compiled policy: its program, explanation templates, fitted encoders
//               and case-base indexes. Load it once; share it between threads freely (every const
//               member is safe for concurrent use); copies are cheap and share the same policy.
//   Blackboard  what the robot knows at a decision, set through typed handles (Input, Member,
//               Behaviour) resolved once from names, so no name is looked up per decision.
//   Decider     one thread's decision context: all scratch state, and the Decision it fills and
//               reuses. One per thread; it keeps its Policy alive.
//   Decision    per candidate the rules broken, utilities, expert opinion, neighbours, PSRB
//               outcome and desirability; the recommendation; explanations rendered on request.
//
// Errors are values (ethos/result.hpp). Nothing here throws, but for std::bad_alloc and for an
// index past the end (Decision::candidate, Candidate::neighbour: std::out_of_range, a bug in the
// caller). JSON requests and decisions are in ethos/json.hpp; scenario runs in ethos/scenarios.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ethos/result.hpp"

namespace ethos {

namespace detail {
struct PolicyData;
struct BlackboardData;
struct DeciderData;
struct Access;   // the bridge to the engine for ethos's own tools (not installed)
}  // namespace detail

// How the knowledge base finds the nearest cases; both give identical opinions.
enum class Retrieval { kd_tree, brute_force };

struct LoadOptions {
    std::optional<std::string> governor;              // which governor, when the program declares several
    std::optional<std::filesystem::path> case_base;   // replaces the policy's case file
    // A folder whose .policy files replace the standard library built into ethos (`std.psrb` is
    // psrb.policy there).
    std::optional<std::filesystem::path> stdlib;
    // Folders searched in order for an import that is not beside the importing file (a project's
    // import path, docs/projects.md).
    std::vector<std::filesystem::path> import_path;
    Retrieval retrieval = Retrieval::kd_tree;
    // A case base that cannot be read is a load problem (its text names file:line:col). When
    // false, the policy loads and every decision comes from the rules alone, saying why
    // (Policy::knowledge_error).
    bool require_knowledge = true;
    // The policy's own file must be a regular file, as an import must: a server reads it again at
    // every reload, where a FIFO or a device would block or never end. False: it may be a stream
    // (`ethos check /dev/stdin`).
    bool regular_file_only = false;
};

// A file given as text. Imports and `policy "…"` items name other sources by relative path,
// resolved against the importing source's name, as on disk.
struct Source {
    std::string name;   // e.g. "policies/facility.policy"
    std::string text;
};

// A candidate behaviour, by its index in the policy.
struct Behaviour {
    std::uint32_t index = 0;
    friend bool operator==(Behaviour, Behaviour) = default;
};

// A member of an enumeration, for a blackboard input of that enumeration.
struct Member {
    const void* policy = nullptr;   // which loaded policy resolved it (a blackboard checks it)
    std::uint32_t enumeration = 0;
    std::uint32_t index = 0;
};

// A blackboard input, or a field inside a record input: `reminder` or `reminder.state`. Every
// field below is checked against what the policy resolves before it is used: a handle written by
// hand, or corrupted, is refused with an Error naming the field ("its `leaf` is 99, not 3").
struct Input {
    static constexpr std::uint32_t none = 0xFFFFFFFF;
    enum class Type : std::uint8_t { number, integer, boolean, string, enumeration, behaviour, record, list };
    const void* policy = nullptr;   // which loaded policy resolved it (a blackboard checks it)
    Type type = Type::number;
    bool optional = false;          // accepts none (Blackboard::clear)
    std::uint32_t input = 0;        // index among the policy's inputs
    std::uint32_t leaf = 0;         // first leaf (scalar slot) of this input or field
    std::uint32_t leaves = 1;       // how many leaves it spans
    std::uint32_t enumeration = none;   // of its value, or of a list's elements; `none` when it has none
    std::uint8_t depth = 0;         // fields below the input
    std::uint16_t path[6] = {};     // field indices, outermost first
};

// A character: one value per trait of the policy, in the policy's trait order.
struct Character {
    std::string name;               // "custom" when built from values
    std::vector<double> traits;
};

class Policy {
public:
    // Reads, checks and compiles `file` with everything it imports, and loads its case base.
    static Loaded<Policy> load(const std::filesystem::path& file, const LoadOptions& options = {});
    // The same from text; `files[0]` is the root. A case file is still read from disk, relative
    // to the root's name, unless `options.case_base` names one.
    static Loaded<Policy> load(std::vector<Source> files, const LoadOptions& options = {});

    const std::string& name() const;                 // the governor's

    // Handles, resolved once. Each fails with a sentence listing what the policy has.
    Result<Input> input(std::string_view path) const;               // "reminder.state"
    Result<Member> member(const Input& input, std::string_view name) const;   // by name or label
    Result<Behaviour> behaviour(std::string_view name) const;
    Result<Character> character(std::string_view name) const;
    // A character from trait values in the policy's order; each must lie in its trait's range
    // (an enum trait's value is the index of one of its levels, trait_levels(i)).
    Result<Character> character(std::span<const double> traits) const;

    std::vector<std::string> inputs() const;          // names, in declaration order
    std::vector<std::string> behaviours() const;      // names, by index
    std::vector<std::string> characters() const;      // names, in declaration order
    std::vector<std::string> traits() const;          // names, in the order of Character::traits
    // The levels of trait i, by index, for an enum trait (`control: Control;`): the labels of its
    // enum's members, Character::traits[i] holding the index of one. Empty for a numeric trait, or
    // an i past the last trait.
    std::vector<std::string> trait_levels(std::size_t i) const;
    std::vector<std::string> values() const;          // the stakeholder values, in check order
    std::string_view behaviour_name(Behaviour b) const;   // empty for a behaviour it does not have

    // Why the case base could not be used (only with require_knowledge = false).
    const std::optional<std::string>& knowledge_error() const;

    // "sha256:…": what this policy was made from — every source file (names and bytes, the
    // standard library's included), the governor chosen, and the case file's name and bytes.
    // Two loads with the same digest decide alike; `ethos serve` names it in every answer.
    const std::string& digest() const;

private:
    friend struct detail::Access;
    explicit Policy(std::shared_ptr<const detail::PolicyData> data);
    std::shared_ptr<const detail::PolicyData> data_;
};

// What the robot knows at one decision. Optional inputs start as none; every other input (and
// every field of a record that is present) must be set before a decision. Setting a value of
// the wrong type fails, and the blackboard remembers it: Decider::decide refuses it until the
// input is set again.
class Blackboard {
public:
    explicit Blackboard(const Policy& policy);
    ~Blackboard();
    Blackboard(const Blackboard&);
    Blackboard(Blackboard&&) noexcept;
    Blackboard& operator=(const Blackboard&);
    Blackboard& operator=(Blackboard&&) noexcept;

    Status set(const Input& at, double value);             // number (finite)
    Status set(const Input& at, std::int64_t value);       // int or number
    Status set(const Input& at, int value) { return set(at, static_cast<std::int64_t>(value)); }
    Status set(const Input& at, bool value);
    Status set(const Input& at, std::string_view value);   // string: strict UTF-8, without NUL bytes
    Status set(const Input& at, const char* value) { return set(at, std::string_view(value)); }
    Status set(const Input& at, Member value);
    Status set(const Input& at, Behaviour value);
    Status set(const Input& at, std::span<const double> values);         // list<number>
    Status set(const Input& at, std::span<const std::int64_t> values);   // list<int>
    Status set(const Input& at, std::span<const Member> values);         // list of an enumeration
    Status set(const Input& at, std::span<const bool> values);           // list<bool>
    Status set(const Input& at, std::span<const std::string_view> values);   // list<string>
    Status set(const Input& at, std::span<const std::string> values);        // list<string>
    Status set(const Input& at, std::span<const Behaviour> values);      // list<behaviour>
    Status clear(const Input& at);                                       // none, for an optional

    // The first input that is not set or was set wrongly, as an Error; ok when all are set.
    Status complete() const;

private:
    friend struct detail::Access;
    std::unique_ptr<detail::BlackboardData> data_;
};

class Decision;

// One thread's decision context. Cheap to keep, costly to create (it sizes its caches to the
// policy): keep one per thread and decide with it again and again. Not for concurrent use.
class Decider {
public:
    explicit Decider(const Policy& policy);
    ~Decider();
    Decider(Decider&&) noexcept;
    Decider& operator=(Decider&&) noexcept;

    const Policy& policy() const;

    // Rates every candidate, in the robot's order, and recommends. Fails (and decides nothing) on
    // an incomplete blackboard or one of another policy, no candidate, or a character of another
    // policy's shape or with a trait outside its range (or not whole, for an int trait).
    Status decide(const Blackboard& blackboard, std::span<const Behaviour> candidates, const Character& character);
    // The seed of a stated tie-break's random draws (`ethos decide --seed`, serve's "seed"), an
    // integer of any size in decimal: every later decision that evaluates the tie-break draws from a
    // generator seeded afresh with it, as CPython's random.seed(seed), so the same inputs and seed
    // give the same choice. Fails (and keeps the seed it had) on anything else. std::nullopt: no
    // seed, the default (a draw is then the tie-break's fault, and the first recommended runs).
    Status set_seed(std::optional<std::string_view> seed);
    // The last decision: the decider's own, reused, valid until the next decide.
    const Decision& decision() const;

private:
    friend struct detail::Access;
    friend class Decision;
    std::unique_ptr<detail::DeciderData> data_;
};

// One element of a per-person value's list (`value v for p in people`, docs/language.md): who it
// is (its `who:`, or the element itself) and its utility, none when it gave `none`.
struct PersonUtility {
    std::string who;
    std::optional<double> utility;
};

struct Neighbour {
    std::int64_t case_id = 0;
    double distance = 0;
    double weight = 0;
    int label = 0;                  // 1 acceptable, 0 not
    std::string_view intention;
};

// A sign that a candidate's decision rests on unfamiliar ground (docs/api.md): an input outside
// what the case base holds in the partition the candidate's query uses, or a nearest case farther
// than that partition's own cases are from theirs. A report only: it never changes a decision.
struct Unfamiliar {
    enum class Kind : std::uint8_t {
        outside_range,   // a numeric feature's value outside [low, high], the range of the partition's cases
        unseen_value,    // a categorical (or boolean) feature's value that no case of the partition has: `held` have
        far_case,        // the nearest case (case_id) at `distance`, above `threshold`
    };
    Kind kind = Kind::outside_range;
    std::string feature;             // outside_range, unseen_value
    std::string value;               // the query's value, as text
    double low = 0, high = 0;        // outside_range
    std::vector<std::string> held;   // unseen_value
    std::int64_t case_id = 0;        // far_case
    double distance = 0, threshold = 0;   // far_case: threshold, the largest distance of a case of the partition to its nearest other
    std::size_t cases = 0;           // the cases of the partition
    std::string message;             // the sentence `ethos decide` prints
};

// A value the policy computed, as the API gives it (Candidate::verdict): typed, in plain C++.
struct FieldValue {
    enum class Type : std::uint8_t { none, integer, number, boolean, string, member, behaviour, list };
    Type type = Type::none;           // none: an optional field without a value
    std::int64_t integer = 0;         // integer
    double number = 0;                // number
    bool boolean = false;             // boolean
    std::string text;                 // string; member: the enum member's label; behaviour: its name
    std::vector<FieldValue> items;    // list
};

// One field of a record the policy computed, by name.
struct Field {
    std::string name;
    FieldValue value;
};

// One candidate of a Decision; a view into it, valid as long as the Decision is.
class Candidate {
public:
    Behaviour behaviour() const;
    std::string_view name() const;
    std::span<const std::int64_t> rules_broken() const;       // rule ids, ascending
    std::span<const double> utilities() const;               // aligned with Policy::values(); an absent value holds 0
    // The utility of value i (as Policy::values()), or none when the value is absent: an optional
    // value (a `number?` utility) that gave `none` for this candidate, its stakeholder not there.
    // For a per-person value, which has no single utility, utility(i) is none and utilities() holds 0.
    std::optional<double> utility(std::size_t i) const;
    // The utilities of per-person value i (as Policy::values()), one per element of its list, in
    // the list's order; empty for a plain value, for a list without elements, and when the value
    // could not be computed (fault()).
    std::vector<PersonUtility> persons(std::size_t i) const;
    double risk() const;
    int opinion() const;                                     // 1 accept, 0 reject, -1 no eligible case
    std::span<const std::string> intention() const;          // the values the agreeing experts had in mind
    std::size_t neighbour_count() const;
    Neighbour neighbour(std::size_t i) const;                // nearest first
    // The signs that its expert opinion rests on unfamiliar ground; empty when it does not.
    std::vector<Unfamiliar> unfamiliar() const;
    // The evaluator's outcome (a member of its `outcome` enum: for the paper's, Algorithm 1 of
    // std.psrb, one of no_opinion_broken … restrict_values), and its branch; both `rules_only`
    // when a run-time fault left the candidate to the rules alone.
    std::string_view outcome() const;
    std::string_view branch() const;
    // An int desirability's 0 or 1; for an evaluator whose desirability is a number, 1 when it
    // is above 0 (acceptable), else 0: desirability_value() gives the number itself.
    int desirability() const;
    double desirability_value() const;                       // the desirability, int or number, as a double
    // The verdict's other fields (beyond outcome, branch, desirability and others), in the verdict
    // record's order; empty when the evaluator was not applied (a fault, the mode `rules_only`).
    std::vector<Field> verdict() const;
    // What failed while rating it, with `file:line:col`, when the rules alone decided.
    std::optional<std::string> fault() const;
    // The explanation, rendered from the policy's templates on first request.
    const std::string& explanation() const;

private:
    friend class Decision;
    Candidate(const Decision* decision, std::size_t index) : d_(decision), i_(index) {}
    const Decision* d_;
    std::size_t i_;
};

// Before its Decider's first decide, a Decision is empty: no candidate, no behaviour to execute,
// an empty text and a null JSON.
class Decision {
public:
    std::size_t size() const;                                // candidates, in the robot's order
    bool empty() const { return size() == 0; }
    Candidate candidate(std::size_t i) const;                // i < size()
    std::span<const std::uint32_t> recommended() const;      // indices of the most desirable
    std::size_t executed() const;                            // the index the robot should execute
    std::optional<Behaviour> executed_behaviour() const;     // none only when empty
    std::string_view tie_break() const;                      // single | preferred | first_recommended | stated
    // Whether some candidate's expert opinion rests on unfamiliar ground (Candidate::unfamiliar).
    bool unfamiliar() const;
    // Every candidate's explanation, and what is recommended, as `ethos decide` prints it.
    std::string text() const;

private:
    friend class Candidate;
    friend class Decider;
    friend struct detail::Access;
    friend struct detail::DeciderData;
    Decision() = default;
    detail::DeciderData* owner_ = nullptr;
};

}  // namespace ethos
