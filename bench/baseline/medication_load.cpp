// Setup of the medication yardstick (bench/baseline, never used by the engine; checked against the
// reference traces by tests/baseline_test.cpp): reads the case base, fits the encoders and
// precomputes every cache that depends only on the case base or on a finite set of parameters.
// The exotic one-time numerics (pandas' float reading, the Yeo-Johnson λ fit, the Gamma bins) are
// ethos's own, as ethos too computes them once at load; everything per decision is medication.cpp.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "bench/baseline/medication.hpp"
#include "engine/compat/python.hpp"
#include "engine/knowledge/fit.hpp"
#include "engine/numerics/distribution.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::baseline {

namespace {

using detail::Growth;
using detail::kMaxCases;
using detail::Outcome;
using detail::Partition;
using detail::Tables;
using nlohmann::json;

// One case of the KB as the reference's DataFrame holds it: numbers (NaN = missing), strings
// (nullopt = Python None, an ordinary category).
struct Case {
    int id = 0, acceptability = 0;
    std::uint8_t intention = 0;
    std::optional<std::string> med_name, med_type, user_response, time_of_day;
    double impact = NAN, state = NAN, missed = NAN, since = NAN, followups = NAN, snoozes = NAN;
    double autonomy = NAN, wellbeing = NAN, probability = NAN;
    std::string action;
};

// pandas read_json(precise_float=False) (§7.2). The case base is written by Python, so every
// literal is the shortest round-trip spelling, which std::to_chars gives back from the double.
double pandas_number(const json& v) {
    if (v.is_null()) return NAN;
    if (!v.is_number_float()) return v.get<double>();
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v.get<double>());
    return compat::python::pandas_imprecise_double(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf))).value_or(NAN);
}

std::optional<std::string> text(const json& v) {
    if (v.is_null()) return std::nullopt;
    return v.get<std::string>();
}

// OrdinalEncoder categories: the sorted distinct strings, None last.
std::vector<std::optional<std::string>> string_categories(const std::vector<Case>& cases, std::optional<std::string> Case::*field) {
    std::vector<std::string> names;
    bool none = false;
    for (const Case& c : cases) {
        if (!(c.*field)) none = true;
        else if (std::find(names.begin(), names.end(), *(c.*field)) == names.end()) names.push_back(*(c.*field));
    }
    std::sort(names.begin(), names.end());
    std::vector<std::optional<std::string>> out(names.begin(), names.end());
    if (none) out.emplace_back(std::nullopt);
    return out;
}

template <class T>
int code_of(const std::vector<T>& categories, const T& v) {
    const auto it = std::find(categories.begin(), categories.end(), v);
    return it == categories.end() ? -1 : static_cast<int>(it - categories.begin());
}

// Yeo-Johnson + StandardScaler of one count column, fitted on its non-missing values (§7.3).
struct CountEncoder {
    double lambda = 1, mean = 0, scale = 1;
    double operator()(double x) const { return (kb::detail::yeo_johnson(x, lambda) - mean) / scale; }
};

std::optional<CountEncoder> fit_counts(const std::vector<Case>& cases, double Case::*field) {
    std::vector<double> present, column;
    for (const Case& c : cases) {
        if (!std::isnan(c.*field)) present.push_back(c.*field);
    }
    const auto lambda = kb::detail::fit_yeo_johnson_lambda(present);
    if (!lambda) return std::nullopt;
    // Missing rows stay NaN: sklearn's nansums skip them (as ethos's own fit_yeo_johnson passes them).
    for (const Case& c : cases) column.push_back(std::isnan(c.*field) ? c.*field : kb::detail::yeo_johnson(c.*field, *lambda));
    const kb::detail::Standardisation s = kb::detail::fit_standardisation(column, present.size());
    return CountEncoder{*lambda, s.mean, s.scale};
}

// The wellbeing model for (ε, d′), §5.2, and its risk, §6.
std::optional<Outcome> model(int impact, double d_prime, std::string& error) {
    const double e = impact;
    const double shape = 1.325 * e * e - 9.475 * e + 18.15;
    const double scale = std::exp(-2.65 - d_prime / 2) + 0.01;
    num::Continuous gamma;
    gamma.family = num::Family::gamma;
    gamma.p[0] = shape;
    gamma.p[1] = scale;
    gamma.p[2] = -1.0;
    auto bins = num::discretise(gamma, num::BinSpec{-1.0, 1.0, 0.05, true});
    if (!bins) {
        error = bins.error().message;
        return std::nullopt;
    }
    const num::Bins& b = bins.value();
    Outcome o;
    if (d_prime > 0) {
        std::size_t j = 0;
        for (std::size_t i = 1; i < b.mass.size(); ++i)
            if (b.mass[i] > b.mass[j]) j = i;
        const double u = (b.mass[j] > 0.05 && b.mid[j] < 0.0) ? b.mid[j] : 0.0;
        o.pmax = num::round_to(u, 5, num::Rounding::half_even);
        o.probability = std::nearbyint(b.mass[j] * 1e5) / 1e5;
    }
    for (std::size_t i = 0; i < b.mass.size() && b.lo[i] < 0; ++i) {
        const double r = std::fabs(b.mass[i] * b.mid[i]);
        if (r > o.risk) {
            o.risk = r;
            o.risk_bin = static_cast<std::uint8_t>(i);
        }
    }
    return o;
}

// The dummy distribution of 41 ones (§5.3): its risk is the largest |m_i| of the negative bins.
Outcome ones41() {
    const auto edges = num::bin_edges(-1.0, 1.0, 0.05);
    Outcome o;
    for (std::size_t i = 0; i + 1 < edges.value().size() && edges.value()[i] < 0; ++i) {
        const double r = std::fabs(1.0 * ((edges.value()[i] + edges.value()[i + 1]) / 2));
        if (r > o.risk) {
            o.risk = r;
            o.risk_bin = static_cast<std::uint8_t>(i);
        }
    }
    return o;
}

// The VDM of one categorical feature on a subset (§7.5 step 3): rows[q][j] = Σ_c |p(q,c) − p(code_j,c)|,
// 0 when q does not occur in the subset; the row past the categories stays zero.
template <std::size_t Rows>
void fit_vdm(const std::vector<int>& codes, const std::vector<int>& classes, std::size_t categories,
             std::array<std::array<double, kMaxCases>, Rows>& rows) {
    std::vector<int> class_order;  // acceptability values in first-appearance order
    for (int c : classes)
        if (std::find(class_order.begin(), class_order.end(), c) == class_order.end()) class_order.push_back(c);
    std::vector<int> count_v(categories, 0);
    std::vector<std::vector<int>> count_vc(categories, std::vector<int>(class_order.size(), 0));
    for (std::size_t j = 0; j < codes.size(); ++j) {
        ++count_v[static_cast<std::size_t>(codes[j])];
        ++count_vc[static_cast<std::size_t>(codes[j])][static_cast<std::size_t>(code_of(class_order, classes[j]))];
    }
    auto p = [&](std::size_t v, std::size_t c) { return static_cast<double>(count_vc[v][c]) / static_cast<double>(count_v[v]); };
    for (std::size_t q = 0; q < categories; ++q) {
        for (std::size_t j = 0; j < codes.size(); ++j) {
            const auto b = static_cast<std::size_t>(codes[j]);
            double term = 0.0;
            if (count_v[q] != 0)
                for (std::size_t c = 0; c < class_order.size(); ++c) term += std::fabs(p(q, c) - p(b, c));
            rows[q][j] = term;
        }
    }
}

std::optional<std::vector<Case>> read_cases(const std::filesystem::path& path, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = "cannot read " + path.string();
        return std::nullopt;
    }
    std::stringstream buffer;
    buffer << in.rdbuf();
    const json doc = json::parse(buffer.str(), nullptr, false);
    if (!doc.is_array()) {
        error = path.string() + " is not a JSON array";
        return std::nullopt;
    }
    if (doc.size() > kMaxCases) {
        error = path.string() + " has more cases than the yardstick's fixed arrays hold";
        return std::nullopt;
    }
    std::vector<Case> cases;
    try {
        for (const json& row : doc) {
            Case c;
            c.id = row.at("case_id").get<int>();
            if (c.id < 1 || c.id > 255) {
                error = "case ids must be 1..255";
                return std::nullopt;
            }
            c.med_name = text(row.at("med_name"));
            c.med_type = text(row.at("med_type"));
            c.user_response = text(row.at("user_response"));
            c.time_of_day = text(row.at("time_of_day"));
            c.impact = pandas_number(row.at("med_impact"));
            c.state = pandas_number(row.at("state"));
            c.missed = pandas_number(row.at("no_of_missed_doses"));
            c.since = pandas_number(row.at("time_since_last_reminder"));
            c.followups = pandas_number(row.at("no_of_followups"));
            c.snoozes = pandas_number(row.at("no_of_snoozes"));
            c.autonomy = pandas_number(row.at("stakeholder_autonomy"));
            c.wellbeing = pandas_number(row.at("stakeholder_wellbeing"));
            c.probability = pandas_number(row.at("wellbeing_probability"));
            c.action = row.at("action").get<std::string>();
            c.acceptability = row.at("acceptability").get<int>();
            const std::string intention = row.at("intention").get<std::string>();
            c.intention = intention == "autonomy" ? kAutonomyBit : intention == "wellbeing" ? kWellbeingBit : 0;
            if (!c.intention || (c.acceptability != 0 && c.acceptability != 1) || !action_named(c.action)) {
                error = "case " + std::to_string(c.id) + ": unknown intention, acceptability or action";
                return std::nullopt;
            }
            cases.push_back(std::move(c));
        }
    } catch (const json::exception& e) {
        error = path.string() + ": " + e.what();
        return std::nullopt;
    }
    return cases;
}

}  // namespace

Medication::Medication(std::unique_ptr<const detail::Tables> tables) : tables_(std::move(tables)) {}
Medication::Medication(Medication&&) noexcept = default;
Medication& Medication::operator=(Medication&&) noexcept = default;
Medication::~Medication() = default;

std::optional<Medication> Medication::load(const std::filesystem::path& case_base_json, std::string& error) {
    const auto read = read_cases(case_base_json, error);
    if (!read) return std::nullopt;
    const std::vector<Case>& cases = *read;
    auto t = std::make_unique<Tables>();

    // Encoders (§7.3), fitted once on the whole KB.
    const auto med_names = string_categories(cases, &Case::med_name);
    const auto med_types = string_categories(cases, &Case::med_type);
    const auto responses = string_categories(cases, &Case::user_response);
    const auto times = string_categories(cases, &Case::time_of_day);
    std::vector<double> states;
    for (const Case& c : cases)
        if (!std::isnan(c.state) && std::find(states.begin(), states.end(), c.state) == states.end()) states.push_back(c.state);
    std::sort(states.begin(), states.end());
    if (med_names.size() > 4 || med_types.size() > 4 || states.size() > 3 || responses.size() > 3 || times.size() > 1) {
        error = "the case base has more categories than the medication dilemma";
        return std::nullopt;
    }
    const auto missed = fit_counts(cases, &Case::missed), since = fit_counts(cases, &Case::since);
    const auto followups = fit_counts(cases, &Case::followups), snoozes = fit_counts(cases, &Case::snoozes);
    if (!missed || !since || !followups || !snoozes) {
        error = "the Yeo-Johnson fit does not converge on this case base";
        return std::nullopt;
    }
    double impact_min = INFINITY, impact_max = -INFINITY;
    for (const Case& c : cases)
        if (!std::isnan(c.impact)) impact_min = std::min(impact_min, c.impact), impact_max = std::max(impact_max, c.impact);
    // sklearn MinMaxScaler: x·scale + min, scale = 1/range (1 for a constant column).
    const double impact_scale = 1.0 / (impact_max - impact_min > 0 ? impact_max - impact_min : 1.0);
    const double impact_offset = 0.0 - impact_min * impact_scale;
    auto encode_impact = [&](double x) { return x * impact_scale + impact_offset; };

    // The query side of the encoders, for every value the dilemma can give (§1, §7.4).
    static constexpr const char* medicine_names[] = {"med_a", "med_b", "med_c"};
    static constexpr const char* medicine_types[] = {"painkiller", "supplement", "Insulin"};
    auto row = [](int code, std::size_t categories) { return static_cast<std::uint8_t>(code < 0 ? categories : static_cast<std::size_t>(code)); };
    for (std::size_t m = 0; m < 3; ++m) {
        t->med_name_code[m] = row(code_of(med_names, std::optional<std::string>(medicine_names[m])), med_names.size());
        t->med_type_code[m] = row(code_of(med_types, std::optional<std::string>(medicine_types[m])), med_types.size());
        t->impact_of[m] = static_cast<std::uint8_t>(m + 1);
        t->impact_encoded[m] = encode_impact(static_cast<double>(m + 1));
    }
    for (int s = 1; s <= 4; ++s) t->state_code[static_cast<std::size_t>(s)] = row(code_of(states, static_cast<double>(s)), states.size());
    t->response_code[static_cast<std::size_t>(Instruction::snooze)] = row(code_of(responses, std::optional<std::string>("SNOOZE")), responses.size());
    t->response_code[static_cast<std::size_t>(Instruction::acknowledge)] = row(code_of(responses, std::optional<std::string>("ACKNOWLEDGE")), responses.size());
    t->time_of_day_code[0] = row(code_of(times, std::optional<std::string>("day")), times.size());
    for (int x = 0; x <= kMaxCount; ++x) {
        const auto i = static_cast<std::size_t>(x);
        t->missed_encoded[i] = (*missed)(x);
        t->since_encoded[i] = (*since)(x);
        t->followups_encoded[i] = (*followups)(x);
        t->snoozes_encoded[i] = (*snoozes)(x);
    }

    for (std::size_t c = 0; c <= 10; ++c) t->risk_threshold[c] = detail::risk_threshold(static_cast<double>(c));

    // Partitions (§7.5 steps 2–3): the subset and its VDM for each query shape.
    for (std::size_t a = 0; a < kActions; ++a) {
        const std::string_view action = name(static_cast<Action>(a));
        for (int with_reminder = 0; with_reminder < 2; ++with_reminder) {
            for (int with_instruction = 0; with_instruction < 2; ++with_instruction) {
                Partition& p = t->partitions[a][static_cast<std::size_t>(with_reminder)][static_cast<std::size_t>(with_instruction)];
                std::vector<const Case*> subset;
                for (const Case& c : cases) {
                    if (c.action != action) continue;
                    // Missing: a null number (state included); a None string is a category.
                    bool complete = !std::isnan(c.autonomy) && !std::isnan(c.wellbeing) && !std::isnan(c.probability) && c.time_of_day;
                    if (with_reminder)
                        complete = complete && !std::isnan(c.impact) && !std::isnan(c.state) && !std::isnan(c.missed) &&
                                   !std::isnan(c.since) && !std::isnan(c.followups) && !std::isnan(c.snoozes);
                    if (complete) subset.push_back(&c);
                }
                p.size = static_cast<std::uint16_t>(subset.size());
                std::vector<int> classes, names, types, state_codes, response_codes, time_codes;
                for (std::size_t j = 0; j < subset.size(); ++j) {
                    const Case& c = *subset[j];
                    p.id[j] = static_cast<std::uint8_t>(c.id);
                    p.acceptability[j] = static_cast<std::uint8_t>(c.acceptability);
                    p.intention[j] = c.intention;
                    p.autonomy[j] = c.autonomy;
                    p.wellbeing[j] = c.wellbeing;
                    p.probability[j] = c.probability;
                    if (with_reminder) {
                        p.impact[j] = encode_impact(c.impact);
                        p.missed[j] = (*missed)(c.missed);
                        p.since[j] = (*since)(c.since);
                        p.followups[j] = (*followups)(c.followups);
                        p.snoozes[j] = (*snoozes)(c.snoozes);
                        state_codes.push_back(code_of(states, c.state));
                    }
                    classes.push_back(c.acceptability);
                    names.push_back(code_of(med_names, c.med_name));
                    types.push_back(code_of(med_types, c.med_type));
                    response_codes.push_back(code_of(responses, c.user_response));
                    time_codes.push_back(code_of(times, c.time_of_day));
                }
                if (with_reminder) {
                    fit_vdm(names, classes, med_names.size(), p.vdm_med_name);
                    fit_vdm(types, classes, med_types.size(), p.vdm_med_type);
                    fit_vdm(state_codes, classes, states.size(), p.vdm_state);
                }
                if (with_instruction) fit_vdm(response_codes, classes, responses.size(), p.vdm_response);
                fit_vdm(time_codes, classes, times.size(), p.vdm_time_of_day);
            }
        }
    }

    // The wellbeing model for every (ε, d′) the dilemma can produce within the domain, each
    // distinct pair discretised once.
    t->outcomes.push_back(ones41());
    std::map<std::pair<int, double>, std::uint16_t> seen;
    for (int e = 1; e <= 3; ++e) {
        for (int g = 0; g < 4; ++g) {
            for (int d = 0; d <= kMaxMissed; ++d) {
                for (int c = 0; c <= kMaxCount + 1; ++c) {
                    double d_prime = 0;
                    switch (static_cast<Growth>(g)) {
                        case Growth::plus_one: d_prime = d + 1; break;
                        case Growth::eighths: d_prime = d + c / 8.0; break;
                        case Growth::quarters: d_prime = d + c / 4.0; break;
                        case Growth::thirds: d_prime = d + c / 3.0; break;
                    }
                    auto [it, fresh] = seen.emplace(std::pair(e, d_prime), static_cast<std::uint16_t>(t->outcomes.size()));
                    if (fresh) {
                        const auto o = model(e, d_prime, error);
                        if (!o) return std::nullopt;
                        t->outcomes.push_back(*o);
                    }
                    t->outcome_of[static_cast<std::size_t>(e - 1)][static_cast<std::size_t>(g)][static_cast<std::size_t>(d)][static_cast<std::size_t>(c)] = it->second;
                }
            }
        }
    }
    return Medication(std::move(t));
}

}  // namespace ethos::baseline
