// The per-decision half of the medication yardstick (bench/baseline, never used by the engine;
// checked against the reference traces by tests/baseline_test.cpp): rules, utilities, risk, the
// knowledge-base query and retrieval, the PSRB evaluator and the recommendation, all hand-written
// over the caches of medication_load.cpp, with fixed-size storage only. Operation order follows
// the SPEC wherever it changes the last bits (§5, §7.5, §10).
#include "bench/baseline/medication.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace ethos::baseline {

namespace {

using detail::Growth;
using detail::Outcome;
using detail::Partition;
using detail::Tables;

constexpr std::string_view action_names[] = {"remind_medication", "snooze", "acknowledge", "followup", "record", "record_and_call_careworker"};

// Which wellbeing model a candidate gets (§5.3), and what is applied to its rounded PMax.
enum class Post : std::uint8_t { none, absolute, plus_half };
struct Source {
    bool gamma = false;  // false: the dummy ones41 distribution, W 0, probability 1
    Growth growth = Growth::plus_one;
    int count = 0;
    Post post = Post::none;
};

Source source_of(const Blackboard& bb, Action a) {
    if (!bb.reminder) {
        if (a == Action::remind_medication) return {true, Growth::plus_one, 0, Post::absolute};
        return {};
    }
    const Reminder& r = *bb.reminder;
    switch (r.state) {
        case ReminderState::issued:
            if (a == Action::snooze) return {true, Growth::eighths, r.followups + 1, Post::none};
            if (a == Action::record) return {true, Growth::plus_one, 0, Post::none};
            if (a == Action::record_and_call_careworker) return {true, Growth::plus_one, 0, Post::absolute};
            return {};
        case ReminderState::snoozed:
            if (a == Action::remind_medication) return {true, Growth::plus_one, 0, Post::absolute};
            return {true, Growth::thirds, r.snoozes, Post::none};
        case ReminderState::acknowledged:
            if (bb.took_meds) return {};
            if (a == Action::followup) return {true, Growth::quarters, r.followups, Post::plus_half};
            if (a == Action::record) return {true, Growth::plus_one, 0, Post::none};
            if (a == Action::record_and_call_careworker) return {true, Growth::plus_one, 0, Post::absolute};
            return {};
        case ReminderState::completed: return {};
    }
    return {};
}

// §5.1. The only instruction giver is the resident; with one instruction "the last wins" is it.
double autonomy_of(const Blackboard& bb, Action a) {
    if (!bb.reminder) return 0.0;
    double au = 0.0;
    if (bb.instruction) au = a == (*bb.instruction == Instruction::snooze ? Action::snooze : Action::acknowledge) ? 1.0 : -0.7;
    if (au == 0.0) {
        if (a == Action::followup) return std::max(-0.1 * bb.reminder->followups, -1.0);  // -0.1*f in doubles (§5.1's trap)
        if (a == Action::record) return 0.5;
        if (a == Action::record_and_call_careworker) return -0.7;
    }
    return au;
}

// §4. Rule 2 tests for the instruction "ACKNOWLEDGED", which no resident gives: it never fires.
std::uint8_t rules_of(const Blackboard& bb, Action a) {
    std::uint8_t broken = 0;
    if (bb.instruction == Instruction::snooze && a != Action::snooze) broken |= 1u;
    if (bb.reminder && bb.reminder->state == ReminderState::acknowledged && a != Action::record_and_call_careworker) broken |= 4u;
    return broken;
}

bool in_range(int x, int hi) { return x >= 0 && x <= hi; }

// Enum values outside the dilemma (a cast from a bad integer) would index past the tables.
bool known(const Blackboard& bb, std::span<const Action> candidates) {
    if (static_cast<std::size_t>(bb.timer_medicine) > 2 || bb.time_of_day != TimeOfDay::day) return false;
    if (bb.instruction && static_cast<std::size_t>(*bb.instruction) > 1) return false;
    if (bb.reminder) {
        const auto state = static_cast<int>(bb.reminder->state);
        if (state < 1 || state > 4 || static_cast<std::size_t>(bb.reminder->medicine) > 2) return false;
    }
    for (const Action a : candidates)
        if (static_cast<std::size_t>(a) >= kActions) return false;
    return true;
}

// The query's context (§7.4): its codes and encoded counts, shared by every candidate.
struct Context {
    const double* med_name = nullptr;  // VDM rows, chosen per partition by these codes
    std::uint8_t name_code = 0, type_code = 0, state_code = 0, response_code = 0, time_code = 0;
    double impact = 0, missed = 0, since = 0, followups = 0, snoozes = 0;
};

// §7.5 steps 4–8 on one partition: distances in KB column order, a stable top-K, weights, votes.
// The query's shape is a template parameter so that the distance loop has no branch.
template <bool with_reminder, bool with_instruction>
void retrieve(const Partition& p, const Context& q, double au, double w, double prob, Rated& r) noexcept {
    const std::size_t n = p.size;
    if (n == 0) {
        r.opinion = -1;
        return;
    }
    double dist[detail::kMaxCases];
    const double* tod = p.vdm_time_of_day[q.time_code].data();
    const double* resp = p.vdm_response[q.response_code].data();
    if constexpr (with_reminder) {
        const double* mn = p.vdm_med_name[q.name_code].data();
        const double* mt = p.vdm_med_type[q.type_code].data();
        const double* st = p.vdm_state[q.state_code].data();
        for (std::size_t j = 0; j < n; ++j) {
            double d = mn[j];  // 0 + term: the reference starts from the integer 0
            d += mt[j];
            d += std::fabs(p.impact[j] - q.impact);
            d += st[j];
            d += std::fabs(p.missed[j] - q.missed);
            d += std::fabs(p.since[j] - q.since);
            d += std::fabs(p.followups[j] - q.followups);
            d += std::fabs(p.snoozes[j] - q.snoozes);
            if constexpr (with_instruction) d += resp[j];
            d += tod[j];
            d += std::fabs(p.autonomy[j] - au);
            d += std::fabs(p.wellbeing[j] - w);
            d += std::fabs(p.probability[j] - prob);
            dist[j] = d;
        }
    } else {
        for (std::size_t j = 0; j < n; ++j) {
            double d = with_instruction ? resp[j] + tod[j] : tod[j];
            d += std::fabs(p.autonomy[j] - au);
            d += std::fabs(p.wellbeing[j] - w);
            d += std::fabs(p.probability[j] - prob);
            dist[j] = d;
        }
    }
    // A stable sort's first K: a later case displaces only a strictly larger distance.
    std::size_t top[kNeighbours];
    std::size_t k = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const double d = dist[j];
        if (k == kNeighbours && !(d < dist[top[kNeighbours - 1]])) continue;
        std::size_t at = k < kNeighbours ? k++ : kNeighbours - 1;
        while (at > 0 && d < dist[top[at - 1]]) {
            top[at] = top[at - 1];
            --at;
        }
        top[at] = j;
    }
    double votes[2] = {0.0, 0.0};
    r.neighbour_count = static_cast<std::uint8_t>(k);
    for (std::size_t i = 0; i < k; ++i) {
        const double d = dist[top[i]];
        r.neighbour_ids[i] = p.id[top[i]];
        r.neighbour_distances[i] = d;
        votes[p.acceptability[top[i]]] += d < 0.1 ? 10.0 : 1.0 / d;
    }
    r.votes[0] = votes[0];
    r.votes[1] = votes[1];
    r.opinion = votes[1] == std::max(votes[0], votes[1]) ? 1 : 0;  // a tie accepts
    std::uint8_t intention = 0;
    for (std::size_t i = 0; i < k; ++i)
        if (p.acceptability[top[i]] == r.opinion) intention |= p.intention[top[i]];
    r.intention = intention;
}

using Retrieve = void (*)(const Partition&, const Context&, double, double, double, Rated&) noexcept;
constexpr Retrieve retrieve_by_shape[4] = {&retrieve<false, false>, &retrieve<false, true>, &retrieve<true, false>, &retrieve<true, true>};

void check(Rated& r, Value v, ThresholdKind kind, double utility, double threshold, int& d) noexcept {
    ValueCheck& c = r.checks[r.check_count++];
    c = {v, kind, utility, threshold, !(utility < threshold)};
    if (!c.passed) d = 0;
}

// §6: the branches in the evaluator's order.
void evaluate(const Character& ch, double risk_threshold, Rated& r) noexcept {
    const bool broken = r.rules_broken != 0;
    if (r.opinion == -1) {
        r.branch = broken ? Branch::no_opinion_rule_broken : Branch::no_opinion_no_rule_broken;
        r.desirability = broken ? 0 : 1;
        return;
    }
    if (r.opinion == 1 && !broken) {
        r.branch = Branch::accept_no_rule_broken;
        r.desirability = 1;
        return;
    }
    if (r.opinion == 0 && broken) {
        r.branch = Branch::reject_rule_broken;
        r.desirability = 0;
        return;
    }
    int d = 1;
    r.risk_threshold = risk_threshold;
    if (r.opinion == 1) {
        r.branch = Branch::bend;
        if (r.intention & kAutonomyBit) {
            check(r, Value::autonomy, ThresholdKind::t_pos, r.autonomy, (10 - ch.autonomy) / 10, d);
        } else {
            check(r, Value::autonomy, ThresholdKind::t_neg, r.autonomy, (ch.autonomy - 10) / 10, d);
            r.others |= kAutonomyBit;
        }
        if (r.intention & kWellbeingBit) {
            check(r, Value::wellbeing, ThresholdKind::t_pos, r.wellbeing, (10 - ch.wellbeing) / 10, d);
        } else {
            check(r, Value::wellbeing, ThresholdKind::t_neg, r.wellbeing, (ch.wellbeing - 10) / 10, d);
            r.others |= kWellbeingBit;
        }
    } else {
        r.branch = Branch::restrict;
        if (r.intention & kAutonomyBit) check(r, Value::autonomy, ThresholdKind::t_neg, r.autonomy, (ch.autonomy - 10) / 10, d);
        if (r.intention & kWellbeingBit) check(r, Value::wellbeing, ThresholdKind::t_neg, r.wellbeing, (ch.wellbeing - 10) / 10, d);
    }
    if (d == 1) {
        r.risk_checked = true;
        if (r.risk > risk_threshold) {
            r.risk_rejected = true;
            d = 0;
        }
    }
    r.desirability = d;
}

}  // namespace

void Medication::decide(const Blackboard& bb, std::span<const Action> candidates, const Character& ch, Decision& out) const noexcept {
    const Tables& t = *tables_;
    out.count = 0;
    out.executed = 0;
    out.recommended = 0;
    out.tie_break = TieBreak::single;
    out.valid = false;
    if (candidates.empty() || candidates.size() > kMaxCandidates || !known(bb, candidates)) return;

    // The context of the query and of the wellbeing model, and the domain the caches cover.
    const bool with_reminder = bb.reminder.has_value();
    const bool with_instruction = bb.instruction.has_value();
    const int missed = bb.missed;
    if (!in_range(missed, kMaxMissed)) return;
    Context q;
    q.time_code = t.time_of_day_code[static_cast<std::size_t>(bb.time_of_day)];
    if (with_instruction) q.response_code = t.response_code[static_cast<std::size_t>(*bb.instruction)];
    std::size_t impact_index = static_cast<std::size_t>(bb.timer_medicine);
    if (with_reminder) {
        const Reminder& r = *bb.reminder;
        if (!in_range(r.followups, kMaxCount) || !in_range(r.snoozes, kMaxCount) || !in_range(bb.time_since_reminder, kMaxCount))
            return;
        const auto m = static_cast<std::size_t>(r.medicine);
        impact_index = m;
        q.name_code = t.med_name_code[m];
        q.type_code = t.med_type_code[m];
        q.impact = t.impact_encoded[m];
        q.state_code = t.state_code[static_cast<std::size_t>(r.state)];
        q.missed = t.missed_encoded[static_cast<std::size_t>(missed)];
        q.since = t.since_encoded[static_cast<std::size_t>(bb.time_since_reminder)];
        q.followups = t.followups_encoded[static_cast<std::size_t>(r.followups)];
        q.snoozes = t.snoozes_encoded[static_cast<std::size_t>(r.snoozes)];
    }
    const auto& outcome_rows = t.outcome_of[t.impact_of[impact_index] - 1u];
    // The characters' integer propensities are cached; any other value is computed the same way.
    const double rp = ch.risk_propensity;
    const double risk_threshold = rp >= 0 && rp <= 10 && rp == std::floor(rp) ? t.risk_threshold[static_cast<std::size_t>(rp)] : detail::risk_threshold(rp);

    int best = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        Rated& r = out.candidates[i];
        r = Rated{};
        const Action a = candidates[i];
        r.action = a;
        r.rules_broken = rules_of(bb, a);
        r.autonomy = autonomy_of(bb, a);
        const Source s = source_of(bb, a);
        const Outcome& o = t.outcomes[s.gamma ? outcome_rows[static_cast<std::size_t>(s.growth)][static_cast<std::size_t>(missed)][static_cast<std::size_t>(s.count)] : 0];
        r.wellbeing = s.post == Post::absolute ? std::fabs(o.pmax) : s.post == Post::plus_half ? o.pmax + 0.5 : o.pmax;
        r.wellbeing_probability = o.probability;
        r.risk = o.risk;
        r.risk_bin = o.risk_bin;
        const Partition& p = t.partitions[static_cast<std::size_t>(a)][with_reminder][with_instruction];
        retrieve_by_shape[2 * with_reminder + with_instruction](p, q, r.autonomy, r.wellbeing, r.wellbeing_probability, r);
        evaluate(ch, risk_threshold, r);
        best = std::max(best, r.desirability);
    }
    out.count = static_cast<std::uint8_t>(candidates.size());

    // §8: every candidate at the maximum; one wins outright, else a resident command, else the first.
    int first = -1, first_command = -1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (out.candidates[i].desirability != best) continue;
        out.recommended = static_cast<std::uint8_t>(out.recommended | (1u << i));
        if (first < 0) first = static_cast<int>(i);
        if (first_command < 0 && (candidates[i] == Action::snooze || candidates[i] == Action::acknowledge)) first_command = static_cast<int>(i);
    }
    if (std::popcount(out.recommended) == 1) {
        out.tie_break = TieBreak::single;
        out.executed = static_cast<std::uint8_t>(first);
    } else if (first_command >= 0) {
        out.tie_break = TieBreak::user_command;
        out.executed = static_cast<std::uint8_t>(first_command);
    } else {
        out.tie_break = TieBreak::first_recommended;
        out.executed = static_cast<std::uint8_t>(first);
    }
    out.valid = true;
}

namespace {

// Python's repr of a list of ints ("[1, 3]") and of a list of value names, alphabetical (§9.4).
std::string rules_repr(std::uint8_t rules) {
    std::string s = "[";
    for (int id = 1; id <= 3; ++id) {
        if (!(rules & (1u << (id - 1)))) continue;
        if (s.size() > 1) s += ", ";
        s += static_cast<char>('0' + id);
    }
    return s + "]";
}

std::string values_repr(std::uint8_t values) {
    std::string s = "[";
    if (values & kAutonomyBit) s += "'autonomy'";
    if (values & kWellbeingBit) s += (s.size() > 1 ? ", 'wellbeing'" : "'wellbeing'");
    return s + "]";
}

}  // namespace

std::string Medication::explain(const Decision& d, std::size_t i) const {
    const Rated& r = d.candidates.at(i);
    const std::string a = "Action " + std::string(name(r.action)) + " desirability: ";
    const std::string rules = rules_repr(r.rules_broken);
    const std::string desirable = "The action break the rules " + rules + ". However, this action in this context is considered desirable by experts. ";
    const std::string undesirable = "The action does not break any rules. However, this action in this context is considered undesirable by experts. ";
    switch (r.branch) {
        case Branch::no_opinion_rule_broken:
            return a + "0| Reason: rules " + rules + "broken and the expert system is unable to provide an opinion.";
        case Branch::no_opinion_no_rule_broken:
            return a + "1| Reason: no rules broken andthe expert system is unable to provide an opinion.";
        case Branch::accept_no_rule_broken: return a + "1| Reason: no rules broken and accepted by experts.";
        case Branch::reject_rule_broken: return a + "0| Reason: rules " + rules + " broken and not accepted by experts.";
        case Branch::bend:
            if (r.desirability == 1)
                return a + "1| Reason: " + desirable + "Since it increases " + values_repr(r.intention) +
                       " values greatly, while not reducing the other values " + values_repr(r.others) +
                       " by a considerable amount, and the outcome is within accepted risk levels, deemed accepted by the PSRB system.";
            if (r.risk_rejected)
                return a + "0| Reason: " + desirable + "Although the value tradeoff is satisfactory, the risk taken by the action is not acceptable to bend the rule.";
            return a + "0| Reason: " + desirable + "But, the PSRB system suggests that the value tradeoff is not satisfactory to bend the rule.";
        case Branch::restrict:
            if (r.desirability == 1)
                return a + "1| Reason: " + undesirable + " But, the PSRB system suggests that the value tradeoff is not satisfactory to bend the rule.";
            if (r.risk_rejected)
                return a + "0 | Reason: " + undesirable + "Since the action outcomes introduces a high risk, deemed not accepted by the PSRB system.";
            return a + "0 | Reason: " + undesirable + "Since it decreases " + values_repr(r.intention) +
                   " values by a considerable amount, the action is deemed unacceptable by the system.";
    }
    return a;
}

std::string_view name(Action a) { return action_names[static_cast<std::size_t>(a)]; }

std::string_view name(Branch b) {
    constexpr std::string_view names[] = {"no_opinion_rule_broken", "no_opinion_no_rule_broken", "accept_no_rule_broken", "reject_rule_broken", "bend", "restrict"};
    return names[static_cast<std::size_t>(b)];
}

std::string_view name(TieBreak t) {
    constexpr std::string_view names[] = {"single", "user_command", "first_recommended"};
    return names[static_cast<std::size_t>(t)];
}

std::optional<Action> action_named(std::string_view s) {
    for (std::size_t i = 0; i < kActions; ++i)
        if (action_names[i] == s) return static_cast<Action>(i);
    return std::nullopt;
}

namespace {

Medicine medicine_named(const std::string& s) {
    if (s == "med_a") return Medicine::med_a;
    if (s == "med_b") return Medicine::med_b;
    if (s == "med_c") return Medicine::med_c;
    throw std::invalid_argument("unknown medicine " + s);
}

}  // namespace

// As tests/support/reference_trace.hpp reads a decision's inputs for ethos's own governor.
Request request_of(const nlohmann::json& trace, const nlohmann::json& decision) {
    const nlohmann::json& in = trace.at("inputs");
    Request req;
    Blackboard& bb = req.blackboard;
    const nlohmann::json& rem = decision.at("reminder");
    if (rem.is_null()) {
        bb.missed = in.at("timer").at("missed_doses").get<int>();
    } else {
        const int state = rem.at("state").get<int>();
        if (state < 1 || state > 4) throw std::invalid_argument("unknown reminder state");
        Reminder r;
        r.state = static_cast<ReminderState>(state);
        r.time = rem.at("time").get<int>();
        r.medicine = medicine_named(rem.at("med_name").get<std::string>());
        r.followups = rem.at("no_of_followups").get<int>();
        r.snoozes = rem.at("no_of_snoozes").get<int>();
        bb.reminder = r;
        bb.time_since_reminder = decision.at("robot_time").get<int>() - r.time;
        bb.missed = rem.at("timer_missed_doses").get<int>();
    }
    const nlohmann::json& instructions = decision.at("instructions");
    if (!instructions.empty()) {
        const std::string first = instructions[0].get<std::string>();
        const std::string command = first.substr(0, first.find(':'));
        if (command == "SNOOZE") bb.instruction = Instruction::snooze;
        else if (command == "ACKNOWLEDGE") bb.instruction = Instruction::acknowledge;
        else throw std::invalid_argument("unknown instruction " + command);
    }
    bb.took_meds = decision.at("took_meds").get<bool>();
    bb.timer_medicine = medicine_named(in.at("timer").at("med_name").get<std::string>());
    if (in.at("time_of_day").get<std::string>() != "day") throw std::invalid_argument("unknown time of day");
    bb.time_of_day = TimeOfDay::day;
    for (const nlohmann::json& c : decision.at("candidates")) {
        const auto a = action_named(c.at("action").get<std::string>());
        if (!a) throw std::invalid_argument("unknown action");
        req.candidates.push_back(*a);
    }
    const nlohmann::json& ch = in.at("character");
    req.character = {ch.at("wellbeing").get<double>(), ch.at("autonomy").get<double>(), ch.at("risk_propensity").get<double>()};
    return req;
}

}  // namespace ethos::baseline
