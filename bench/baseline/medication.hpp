// A hand-specialised C++ evaluator of the medication dilemma's governor (SPEC §3–§9): the
// yardstick the benches measure ethos's compiled policies against. It is never used by the
// engine; tests/baseline_test.cpp checks it against every governor call of the reference traces.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ethos::baseline {

// The dilemma's enums, in the SPEC's order (§1).
enum class Action : std::uint8_t { remind_medication, snooze, acknowledge, followup, record, record_and_call_careworker };
enum class ReminderState : std::uint8_t { issued = 1, snoozed = 2, acknowledged = 3, completed = 4 };
enum class TimeOfDay : std::uint8_t { day };
enum class Medicine : std::uint8_t { med_a, med_b, med_c };
enum class Instruction : std::uint8_t { snooze, acknowledge };  // the resident's responses

inline constexpr std::size_t kActions = 6;
inline constexpr std::size_t kMaxCandidates = 8;
inline constexpr std::size_t kNeighbours = 3;  // K of the k-NN (§7.5)
// The domain the caches of `load` cover: missed doses 0..kMaxMissed and every other count
// (follow-ups, snoozes, time since the reminder) 0..kMaxCount. A call outside it is refused
// (Decision::valid is false) rather than computed with numerics that are not precomputed.
inline constexpr int kMaxMissed = 31;
inline constexpr int kMaxCount = 63;

struct Reminder {
    ReminderState state = ReminderState::issued;
    int time = 0;
    Medicine medicine = Medicine::med_a;
    int followups = 0, snoozes = 0;
};

struct Blackboard {
    std::optional<Reminder> reminder;
    int time_since_reminder = 0;               // t − reminder.time; meaningful with a reminder
    int missed = 0;                            // the timer's missed doses
    std::optional<Instruction> instruction;    // the first instruction of the step, from patient_0
    bool took_meds = false;
    Medicine timer_medicine = Medicine::med_a;
    TimeOfDay time_of_day = TimeOfDay::day;
};

struct Character {
    double wellbeing = 0, autonomy = 0, risk_propensity = 0;
};

enum class Branch : std::uint8_t {  // §6, in the evaluator's order; names as evaluation.branch
    no_opinion_rule_broken, no_opinion_no_rule_broken, accept_no_rule_broken, reject_rule_broken, bend, restrict
};
enum class Value : std::uint8_t { autonomy, wellbeing };
enum class ThresholdKind : std::uint8_t { t_pos, t_neg };
enum class TieBreak : std::uint8_t { single, user_command, first_recommended };

// Sets of values (intention, the bend's "others") as bitmasks.
inline constexpr std::uint8_t kAutonomyBit = 1, kWellbeingBit = 2;

struct ValueCheck {
    Value value = Value::autonomy;
    ThresholdKind kind = ThresholdKind::t_pos;
    double utility = 0, threshold = 0;
    bool passed = false;
};

struct Rated {  // one candidate: everything a trace records of it except strings
    Action action = Action::remind_medication;
    std::uint8_t rules_broken = 0;  // bit r−1 set when rule r is broken
    double autonomy = 0, wellbeing = 0, wellbeing_probability = 0, risk = 0;
    std::uint8_t risk_bin = 0;
    int opinion = -1;
    std::uint8_t intention = 0;     // kAutonomyBit | kWellbeingBit
    std::uint8_t neighbour_count = 0;
    std::array<std::uint8_t, kNeighbours> neighbour_ids{};  // case ids (1..152)
    std::array<double, kNeighbours> neighbour_distances{};
    double votes[2] = {0, 0};
    Branch branch = Branch::no_opinion_no_rule_broken;
    std::uint8_t check_count = 0;
    std::array<ValueCheck, 2> checks{};
    std::uint8_t others = 0;        // the bend's values outside the intention (explanation E5)
    double risk_threshold = 0;      // meaningful for bend and restrict
    bool risk_checked = false, risk_rejected = false;
    int desirability = 0;
};

struct Decision {
    std::array<Rated, kMaxCandidates> candidates{};
    std::uint8_t count = 0;
    std::uint8_t executed = 0;
    std::uint8_t recommended = 0;   // bit i set when candidate i is recommended
    TieBreak tie_break = TieBreak::single;
    bool valid = false;             // false: no candidate, too many, an unknown enum value, or outside the cached domain
};

struct Request {
    Blackboard blackboard;
    std::vector<Action> candidates;
    Character character;
};

namespace detail {

inline constexpr std::size_t kMaxCases = 160;  // the reference's case base has 152

// What the wellbeing model gives for one (ε, d′), already rounded as the trace stores it (§5.2).
struct Outcome {
    double pmax = 0;         // round(PMax, 5), before abs or +0.5
    double probability = 1;  // rint(P·1e5)/1e5, or 1.0
    double risk = 0;         // max over the negative bins of |P_i·m_i| (§6)
    std::uint8_t risk_bin = 0;
};

// The eligible cases of one query shape (§7.5: action, reminder or not, instruction or not), in
// KB order, as structure-of-arrays columns, with the VDM of that subset as per-case terms.
struct Partition {
    std::uint16_t size = 0;
    std::array<std::uint8_t, kMaxCases> id{}, acceptability{}, intention{};
    // Encoded numerics (§7.3).
    std::array<double, kMaxCases> impact{}, missed{}, since{}, followups{}, snoozes{}, autonomy{}, wellbeing{}, probability{};
    // vdm_x[q][j]: the VDM distance from query code q to case j; the last row (code −1 or a
    // code absent from the subset) is all zeros.
    std::array<std::array<double, kMaxCases>, 5> vdm_med_name{}, vdm_med_type{};
    std::array<std::array<double, kMaxCases>, 4> vdm_state{}, vdm_response{};
    std::array<std::array<double, kMaxCases>, 2> vdm_time_of_day{};
};

enum class Growth : std::uint8_t { plus_one, eighths, quarters, thirds };  // d′ = d + 1, d + c/8, d + c/4, d + c/3

struct Tables {
    std::array<std::array<std::array<Partition, 2>, 2>, kActions> partitions{};  // [action][reminder][instruction]
    std::vector<Outcome> outcomes;  // [0] is the dummy ones41 distribution
    // outcome index by [impact − 1][growth][d][c]
    std::array<std::array<std::array<std::array<std::uint16_t, kMaxCount + 2>, kMaxMissed + 1>, 4>, 3> outcome_of{};
    // Query codes (§7.3), the zero row where the category is unknown.
    std::array<std::uint8_t, 3> med_name_code{}, med_type_code{}, impact_of{};
    std::array<double, 3> impact_encoded{};
    std::array<std::uint8_t, 5> state_code{};  // by ReminderState (index 0 unused)
    std::array<std::uint8_t, 2> response_code{};
    std::array<std::uint8_t, 1> time_of_day_code{};
    std::array<double, kMaxCount + 1> missed_encoded{}, since_encoded{}, followups_encoded{}, snoozes_encoded{};
    std::array<double, 11> risk_threshold{};  // by the integer risk propensities 0..10
};

// numpy's round(2) of the risk threshold (§6): rint on the scaled double.
inline double risk_threshold(double risk_propensity) noexcept {
    return std::nearbyint(((std::exp(risk_propensity / 4.17) - 1) / 10) * 100) / 100;
}

}  // namespace detail

class Medication {
public:
    // Setup: reads the case base, fits the encoders, precomputes every cache. May allocate.
    static std::optional<Medication> load(const std::filesystem::path& case_base_json, std::string& error);
    // One governor call. noexcept, const (safe from many threads), no heap allocation, no strings.
    void decide(const Blackboard& bb, std::span<const Action> candidates, const Character& ch, Decision& out) const noexcept;
    // The explanation text of candidate i, exactly as the trace's "explanation" string (§9.1).
    std::string explain(const Decision& d, std::size_t i) const;

    Medication(Medication&&) noexcept;
    Medication& operator=(Medication&&) noexcept;
    ~Medication();

private:
    explicit Medication(std::unique_ptr<const detail::Tables> tables);
    std::unique_ptr<const detail::Tables> tables_;  // large: kept off the stack
};

// The trace's view of one governor call (for the test and the bench).
Request request_of(const nlohmann::json& trace, const nlohmann::json& decision);
std::string_view name(Action);   // the action's name as in the traces
std::string_view name(Branch);   // as the trace's evaluation.branch
std::string_view name(TieBreak); // as the trace's tie_break
std::optional<Action> action_named(std::string_view);

}  // namespace ethos::baseline
