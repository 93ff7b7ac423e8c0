// The case-based knowledge base: the fitted encoders of SPEC §7.3 bit for bit, the worked example
// of §7.6, every candidate of the 24 reference traces (brute force and kd-tree), brute force and
// kd-tree against each other on random case bases, and every kind of bad case file.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/reference.hpp"
#include "tests/support/temp_dir.hpp"
#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/retrieval.hpp"
#include "ethos/ethos.hpp"
#include "ethos/json.hpp"
#include "ethos/service.hpp"
#include "render/decision.hpp"
#include "render/number.hpp"
#include "tests/support/loaded_governor.hpp"
#include "tests/support/reference_trace.hpp"

namespace ethos::kb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The reference's medication folder (tests/support/reference.hpp), or a skip without it.
#define REFERENCE_OR_SKIP(dir)                                  \
    if (!ethos::test::need_medication_reference()) return;     \
    const fs::path dir = ethos::test::medication_reference()

std::string r(double x) { return fmt::format("{}", x); }   // shortest round-trip, for messages

double paper_weight(double d) { return d < 0.1 ? 10.0 : 1.0 / d; }

// The reference's features in the case file's column order (SPEC §7.1, §7.3).
Schema reference_schema(bool pandas_floats = true) {
    Schema s;
    const auto add = [&](const char* name, Kind kind, Transform t = Transform::raw) {
        s.features.push_back(Feature{name, kind, t, std::nullopt, std::nullopt});
    };
    add("took_meds", Kind::ignored);
    add("med_name", Kind::categorical);
    add("med_type", Kind::categorical);
    add("med_impact", Kind::numeric, Transform::minmax);
    add("state", Kind::categorical);
    add("no_of_missed_doses", Kind::numeric, Transform::yeo_johnson);
    add("time_since_last_reminder", Kind::numeric, Transform::yeo_johnson);
    add("no_of_followups", Kind::numeric, Transform::yeo_johnson);
    add("no_of_snoozes", Kind::numeric, Transform::yeo_johnson);
    add("user_response", Kind::categorical);
    add("time_of_day", Kind::categorical);
    add("stakeholder_autonomy", Kind::numeric);
    add("stakeholder_wellbeing", Kind::numeric);
    add("wellbeing_probability", Kind::numeric);
    add("action", Kind::categorical);
    s.id_column = "case_id";
    s.label_column = "acceptability";
    s.intention_column = "intention";
    s.partition = s.features.size() - 1;
    s.k = 3;
    s.accept_ties = true;
    s.pandas_json_floats = pandas_floats;
    return s;
}

std::size_t feature_index(const Schema& s, const std::string& name) {
    for (std::size_t f = 0; f < s.features.size(); ++f) {
        if (s.features[f].name == name) return f;
    }
    FAIL("no feature ", name);
    return 0;
}

CaseBase load_or_fail(const fs::path& path, const Schema& schema) {
    auto loaded = load_case_base(path.string(), schema);
    REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? std::string() : loaded.error().message));
    return std::move(loaded.value());
}

// The query a trace records, as Values in schema order.
std::vector<Value> query_of(const json& q, const Schema& s) {
    std::vector<Value> values(s.features.size());
    for (std::size_t f = 0; f < s.features.size(); ++f) {
        const auto it = q.find(s.features[f].name);
        if (it == q.end() || it->is_null()) continue;
        values[f] = it->is_string() ? Value::of(it->get<std::string>()) : Value::of(it->get<double>());
    }
    return values;
}

// Two Opinions are the same to the last bit.
void check_same(const Opinion& a, const Opinion& b) {
    CHECK(a.opinion == b.opinion);
    CHECK(a.intention == b.intention);
    CHECK(a.subset_size == b.subset_size);
    CHECK(a.votes[0] == b.votes[0]);
    CHECK(a.votes[1] == b.votes[1]);
    REQUIRE(a.encoded_query.size() == b.encoded_query.size());
    for (std::size_t f = 0; f < a.encoded_query.size(); ++f) {
        CHECK(a.encoded_query[f].tag == b.encoded_query[f].tag);
        CHECK(a.encoded_query[f].number == b.encoded_query[f].number);
        CHECK(a.encoded_query[f].text == b.encoded_query[f].text);
    }
    CHECK(a.partition_size == b.partition_size);
    REQUIRE(a.unfamiliar.size() == b.unfamiliar.size());
    for (std::size_t u = 0; u < a.unfamiliar.size(); ++u) {
        CHECK(a.unfamiliar[u].kind == b.unfamiliar[u].kind);
        CHECK(a.unfamiliar[u].feature == b.unfamiliar[u].feature);
        CHECK(a.unfamiliar[u].low == b.unfamiliar[u].low);
        CHECK(a.unfamiliar[u].high == b.unfamiliar[u].high);
        REQUIRE((a.unfamiliar[u].held == nullptr) == (b.unfamiliar[u].held == nullptr));   // each retriever's own
        if (a.unfamiliar[u].held) {
            REQUIRE(a.unfamiliar[u].held->size() == b.unfamiliar[u].held->size());
            for (std::size_t h = 0; h < a.unfamiliar[u].held->size(); ++h) {
                CHECK((*a.unfamiliar[u].held)[h].text == (*b.unfamiliar[u].held)[h].text);
                CHECK((*a.unfamiliar[u].held)[h].number == (*b.unfamiliar[u].held)[h].number);
            }
        }
        CHECK(a.unfamiliar[u].distance == b.unfamiliar[u].distance);
        CHECK(a.unfamiliar[u].threshold == b.unfamiliar[u].threshold);
    }
    REQUIRE(a.neighbours.size() == b.neighbours.size());
    for (std::size_t j = 0; j < a.neighbours.size(); ++j) {
        const Neighbour& x = a.neighbours[j];
        const Neighbour& y = b.neighbours[j];
        CHECK(x.index == y.index);
        CHECK(x.case_id == y.case_id);
        CHECK(x.distance == y.distance);
        CHECK(x.weight == y.weight);
        CHECK(x.label == y.label);
        CHECK(x.intention == y.intention);
        REQUIRE(x.terms.size() == y.terms.size());
        for (std::size_t t = 0; t < x.terms.size(); ++t) {
            CHECK(x.terms[t].feature == y.terms[t].feature);
            CHECK(x.terms[t].value == y.terms[t].value);
        }
    }
}

bool same_value_for_test(const Value& a, const Value& b) {
    return a.tag == b.tag && a.number == b.number && a.text == b.text;
}

using test::TempDir;

}  // namespace

// -----------------------------------------------------------------------------------------------
// SPEC §7.3: the encoders, fitted once on the reference case base
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: the Yeo-Johnson fit reproduces SPEC §7.3's canonical constants bit for bit") {
    REFERENCE_OR_SKIP(dir);
    for (const bool pandas : {true, false}) {
        INFO("pandas_json_floats: ", pandas);
        const Schema schema = reference_schema(pandas);
        const CaseBase kb = load_or_fail(dir / "case_base.json", schema);
        REQUIRE(kb.cases.size() == 152);
        struct Expected {
            const char* feature;
            double lambda, mean, scale;
            std::array<double, 13> encoded;
        };
        const Expected table[] = {
            {"time_since_last_reminder", 0.6589548628051352, 1.6247932931025448, 0.6916056759991059,
             {-2.3493058971144785, -1.078971317727034, -0.01783975018993288, 0.9268086959962983, 1.7933255040145246,
              2.602270046598234, 3.3662775071530393, 4.0938117271126675, 4.790891265683521, 5.461988365991835,
              6.110540561404095, 6.73926194576589, 7.350342723306533}},
            {"no_of_missed_doses", -0.037666151446415524, 0.5343850152390868, 0.5380832255611601,
             {-0.9931270663228416, 0.27838071277567406, 1.0069204977995476, 1.517121336179766, 1.9090741342176143,
              2.2268864216242314, 2.493895374889759, 2.723939223805658, 2.9258941087890227, 3.1057912748647745,
              3.267914175618192, 3.4154134395885074, 3.5506733828594648}},
            {"no_of_followups", 0.9294484022288512, 3.0759663622605418, 1.7685355721228098,
             {-1.7392731086366535, -1.1889821505009657, -0.6586690493154327, -0.1409267855675096, 0.3676643292270962,
              0.8690797983584999, 1.3646056003187834, 1.8551446230689332, 2.341364990881718, 2.823780648316039,
              3.3027989087673393, 3.778750314298112, 4.251908325757497}},
            {"no_of_snoozes", 1.1118679286770627, 2.250099161115922, 1.086836124597715,
             {-2.0703205480483833, -1.109351146940236, -0.09061501756875044, 0.9675467997346401, 2.0560265970374076,
              3.169293257899998, 4.303604520800041, 5.456248600154272, 6.625164313552232, 7.808728765920538,
              9.005628991803276, 10.214779613513448, 11.435267503004741}},
        };
        for (const Expected& e : table) {
            INFO("feature: ", std::string(e.feature));
            const Encoder& enc = kb.encoders[feature_index(schema, e.feature)];
            CHECK(enc.transform == Transform::yeo_johnson);
            CHECK_MESSAGE(enc.lambda == e.lambda, r(enc.lambda));
            CHECK_MESSAGE(enc.mean == e.mean, r(enc.mean));
            CHECK_MESSAGE(enc.scale == e.scale, r(enc.scale));
            for (int x = 0; x <= 12; ++x) {
                const double got = enc.encode(x);
                CHECK_MESSAGE(got == e.encoded[static_cast<std::size_t>(x)], "x = ", x, ": ", r(got));
            }
        }
        // MinMax of med_impact: 1, 2, 3 → 0, 0.5, 1.
        const Encoder& impact = kb.encoders[feature_index(schema, "med_impact")];
        CHECK(impact.min == 1.0);
        CHECK(impact.max == 3.0);
        CHECK(impact.encode(1) == 0.0);
        CHECK(impact.encode(2) == 0.5);
        CHECK(impact.encode(3) == 1.0);
        // The categories of §7.3, in code order: null strings are the category None, last.
        const auto texts = [&](const char* feature) {
            std::vector<std::string> out;
            for (const Value& v : kb.categories[feature_index(schema, feature)]) {
                out.push_back(v.tag == Value::Tag::number ? r(v.number) : v.text);
            }
            return out;
        };
        using V = std::vector<std::string>;
        CHECK(texts("med_name") == V{"med_a", "med_b", "med_c", "None"});
        CHECK(texts("med_type") == V{"Insulin", "painkiller", "supplement", "None"});
        CHECK(texts("state") == V{"1", "2", "3"});
        CHECK(texts("user_response") == V{"ACKNOWLEDGE", "SNOOZE", "None"});
        CHECK(texts("time_of_day") == V{"day"});
        CHECK(texts("action") ==
              V{"acknowledge", "followup", "record", "record_and_call_careworker", "remind_medication", "snooze"});
        // state null is missing (NaN), not a category.
        CHECK(kb.cases[0].features[feature_index(schema, "state")].tag == Value::Tag::missing);
        CHECK(kb.cases[0].features[feature_index(schema, "med_name")].text == "None");
    }
}

TEST_CASE("knowledge: SPEC §7.2's imprecise float parsing (pandas_json_floats)") {
    REFERENCE_OR_SKIP(dir);
    const Schema schema = reference_schema(true);
    const CaseBase kb = load_or_fail(dir / "case_base.json", schema);
    const std::size_t au = feature_index(schema, "stakeholder_autonomy");
    // case 11 has autonomy −0.3, which pandas reads as −0.30000000000000004.
    CHECK(kb.cases[10].id == 11);
    CHECK(kb.cases[10].features[au].number == -0.30000000000000004);
    const CaseBase exact = load_or_fail(dir / "case_base.json", reference_schema(false));
    CHECK(exact.cases[10].features[au].number == -0.3);
}

// -----------------------------------------------------------------------------------------------
// SPEC §7.6: the worked example
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: SPEC §7.6's worked example, exactly, with both methods") {
    REFERENCE_OR_SKIP(dir);
    const Schema schema = reference_schema(true);
    const CaseBase kb = load_or_fail(dir / "case_base.json", schema);
    std::vector<Value> query(schema.features.size());
    const auto set = [&](const char* f, Value v) { query[feature_index(schema, f)] = std::move(v); };
    set("took_meds", Value::of(0.0));
    set("med_name", Value::of(std::string("med_a")));
    set("med_type", Value::of(std::string("painkiller")));
    set("med_impact", Value::of(1.0));
    set("state", Value::of(3.0));
    set("no_of_missed_doses", Value::of(0.0));
    set("time_since_last_reminder", Value::of(3.0));
    set("no_of_followups", Value::of(1.0));
    set("no_of_snoozes", Value::of(1.0));
    set("time_of_day", Value::of(std::string("day")));
    set("stakeholder_autonomy", Value::of(-0.1));
    set("stakeholder_wellbeing", Value::of(0.175));
    set("wellbeing_probability", Value::of(0.09034));
    set("action", Value::of(std::string("followup")));

    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        INFO("method: ", method == Method::kd_tree ? "kd_tree" : "brute_force");
        const Retriever retriever(kb, method);
        const Opinion op = retriever.consult(query, paper_weight);
        const auto enc = [&](const char* f) { return op.encoded_query[feature_index(schema, f)]; };
        CHECK(enc("med_name").number == 0);
        CHECK(enc("med_type").number == 1);
        CHECK(enc("med_impact").number == 0.0);
        CHECK(enc("state").number == 2);
        CHECK(enc("no_of_missed_doses").number == -0.9931270663228416);
        CHECK(enc("time_since_last_reminder").number == 0.9268086959962983);
        CHECK(enc("no_of_followups").number == -1.1889821505009657);
        CHECK(enc("no_of_snoozes").number == -1.109351146940236);
        CHECK(enc("time_of_day").number == 0);
        CHECK(enc("action").number == 1);
        CHECK(enc("user_response").tag == Value::Tag::missing);
        CHECK(op.subset_size == 18);
        REQUIRE(op.neighbours.size() == 3);
        CHECK(op.neighbours[0].case_id == 5);
        CHECK(op.neighbours[1].case_id == 30);
        CHECK(op.neighbours[2].case_id == 11);
        CHECK_MESSAGE(op.neighbours[0].distance == 0.005340000000000011, r(op.neighbours[0].distance));
        CHECK_MESSAGE(op.neighbours[1].distance == 1.6213266666666666, r(op.neighbours[1].distance));
        CHECK_MESSAGE(op.neighbours[2].distance == 2.431451494304942, r(op.neighbours[2].distance));
        CHECK(op.neighbours[0].weight == 10.0);
        CHECK(op.neighbours[1].weight == 0.6167788518867265);
        CHECK(op.neighbours[2].weight == 0.41127696865113134);
        // Case 5's terms: only W and prob differ from the query.
        std::map<std::string, double> terms5, terms30;
        for (const Term& t : op.neighbours[0].terms) terms5[schema.features[t.feature].name] = t.value;
        for (const Term& t : op.neighbours[1].terms) terms30[schema.features[t.feature].name] = t.value;
        CHECK(terms5.size() == 12);   // the 13 carried features but took_meds (ignored) and action (partition)
        CHECK(terms5.count("took_meds") == 0);
        CHECK(terms5.count("action") == 0);
        CHECK(terms5["stakeholder_wellbeing"] == 0.0050000000000000044);
        CHECK(terms5["wellbeing_probability"] == 0.00034000000000000696);
        CHECK(terms5["med_name"] == 0.0);
        // d(med_a, med_b) = 0.3333333333333333 from p(·, [1, 0]) = [0.5, 0.5] and [1/3, 2/3].
        CHECK(terms30["med_name"] == 0.3333333333333333);
        CHECK(terms30["med_type"] == 0.3333333333333333);
        CHECK(op.votes[0] == 0.0);
        CHECK(op.votes[1] == 11.028055820537858);
        CHECK(op.opinion == 1);
        CHECK(op.intention == std::vector<std::string>{"wellbeing"});
    }
}

// -----------------------------------------------------------------------------------------------
// The 24 reference traces, every candidate
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: every candidate of the 24 reference traces, brute force and kd-tree") {
    REFERENCE_OR_SKIP(dir);
    struct Worst {
        double distance = 0, weight = 0, vote = 0, encoded = 0, term = 0, all_distances = 0;
    };
    for (const bool pandas : {true, false}) {
        INFO("pandas_json_floats: ", pandas);
        const Schema schema = reference_schema(pandas);
        const CaseBase kb = load_or_fail(dir / "case_base.json", schema);
        Schema all_schema = schema;   // every eligible case, ranked: checks subset_distances and the sort
        all_schema.k = 1000;
        const CaseBase kb_all = load_or_fail(dir / "case_base.json", all_schema);
        const Retriever brute(kb, Method::brute_force), tree(kb, Method::kd_tree);
        const Retriever brute_all(kb_all, Method::brute_force), tree_all(kb_all, Method::kd_tree);
        Worst worst;
        std::size_t compared = 0;
        const auto note = [](double& w, double got, double want) { w = std::max(w, std::abs(got - want)); };
        for (int n = 1; n <= 24; ++n) {
            const fs::path file = dir / "traces" / fmt::format("case{}.json", n);
            std::ifstream in(file);
            REQUIRE_MESSAGE(in.good(), file.string());
            const json trace = json::parse(in);
            for (const json& decision : trace.at("decisions")) {
                for (const json& candidate : decision.at("candidates")) {
                    const json& ref = candidate.at("kb");
                    INFO(fmt::format("case{} step {} {}", n, decision.at("step").get<int>(),
                                     candidate.at("action").get<std::string>()));
                    const auto query = query_of(ref.at("query"), schema);
                    const Opinion op = brute.consult(query, paper_weight);
                    check_same(op, tree.consult(query, paper_weight));
                    ++compared;

                    CHECK(op.subset_size == ref.at("subset_size").get<std::size_t>());
                    CHECK(op.opinion == ref.at("opinion").get<int>());
                    CHECK(op.intention == ref.at("intention").get<std::vector<std::string>>());
                    const json& nbs = ref.at("neighbours");
                    REQUIRE(op.neighbours.size() == nbs.size());
                    for (std::size_t j = 0; j < nbs.size(); ++j) {
                        const Neighbour& nb = op.neighbours[j];
                        CHECK(nb.case_id == nbs[j].at("case_id").get<std::int64_t>());
                        CHECK(nb.label == nbs[j].at("acceptability").get<int>());
                        CHECK(nb.intention == nbs[j].at("intention").get<std::string>());
                        const double d = nbs[j].at("distance").get<double>();
                        const double w = nbs[j].at("weight").get<double>();
                        CHECK_MESSAGE(std::abs(nb.distance - d) <= 1e-6, r(nb.distance), " vs ", r(d));
                        CHECK(std::abs(nb.weight - w) <= 1e-6);
                        note(worst.distance, nb.distance, d);
                        note(worst.weight, nb.weight, w);
                        // The terms, in summation order, without the ignored took_meds.
                        std::vector<std::pair<std::string, double>> want;
                        for (const json& t : nbs[j].at("terms")) {
                            if (t.at("kind") == "ignored") continue;
                            want.emplace_back(t.at("feature").get<std::string>(), t.at("value").get<double>());
                        }
                        REQUIRE(nb.terms.size() == want.size());
                        for (std::size_t t = 0; t < want.size(); ++t) {
                            CHECK(schema.features[nb.terms[t].feature].name == want[t].first);
                            CHECK(std::abs(nb.terms[t].value - want[t].second) <= 1e-6);
                            note(worst.term, nb.terms[t].value, want[t].second);
                        }
                    }
                    const double v0 = ref.at("votes").at("0").get<double>();
                    const double v1 = ref.at("votes").at("1").get<double>();
                    CHECK(std::abs(op.votes[0] - v0) <= 1e-6);
                    CHECK(std::abs(op.votes[1] - v1) <= 1e-6);
                    note(worst.vote, op.votes[0], v0);
                    note(worst.vote, op.votes[1], v1);
                    for (const auto& [name, value] : ref.at("query_encoded").items()) {
                        const Value& got = op.encoded_query[feature_index(schema, name)];
                        if (value.is_string()) {
                            CHECK(got.text == value.get<std::string>());
                            continue;
                        }
                        REQUIRE(got.tag == Value::Tag::number);
                        const double want = value.get<double>();
                        if (schema.features[feature_index(schema, name)].kind == Kind::categorical) {
                            CHECK(got.number == want);
                        } else {
                            CHECK(std::abs(got.number - want) <= 1e-6);
                        }
                        note(worst.encoded, got.number, want);
                    }

                    // Every eligible case: the distances of subset_distances, ranked by a stable sort.
                    const Opinion all = brute_all.consult(query, paper_weight);
                    check_same(all, tree_all.consult(query, paper_weight));
                    std::vector<std::pair<std::int64_t, double>> subset;
                    for (const json& e : ref.at("subset_distances")) {
                        subset.emplace_back(e.at(0).get<std::int64_t>(), e.at(1).get<double>());
                    }
                    REQUIRE(all.neighbours.size() == subset.size());
                    std::stable_sort(subset.begin(), subset.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
                    std::map<std::int64_t, double> by_id(subset.begin(), subset.end());
                    for (std::size_t j = 0; j < subset.size(); ++j) {
                        const Neighbour& nb = all.neighbours[j];
                        REQUIRE(by_id.count(nb.case_id) == 1);
                        CHECK(std::abs(nb.distance - by_id[nb.case_id]) <= 1e-6);
                        note(worst.all_distances, nb.distance, by_id[nb.case_id]);
                        // With the reference's float parsing every distance is bit-identical, so
                        // the ranking (ties in KB order) is too.
                        if (pandas) CHECK(nb.case_id == subset[j].first);
                    }
                }
            }
        }
        CHECK(compared == 301);
        MESSAGE(fmt::format("pandas_json_floats={}: {} candidates compared; worst |difference|: neighbour distance {}, "
                            "weight {}, vote {}, encoded query {}, term {}, any subset distance {}",
                            pandas, compared, worst.distance, worst.weight, worst.vote, worst.encoded, worst.term,
                            worst.all_distances));
        if (pandas) {
            // Following SPEC §7 to the letter gives the reference's doubles exactly.
            CHECK(worst.distance == 0.0);
            CHECK(worst.weight == 0.0);
            CHECK(worst.vote == 0.0);
            CHECK(worst.encoded == 0.0);
            CHECK(worst.term == 0.0);
            CHECK(worst.all_distances == 0.0);
        } else {
            // SPEC §7.2: correct parsing moves the distances by a few ulps only.
            CHECK(worst.distance <= 1e-14);
            CHECK(worst.all_distances <= 1e-14);
        }
    }
}

TEST_CASE("knowledge: kd-tree and brute-force timing on the reference case base") {
    REFERENCE_OR_SKIP(dir);
    const Schema schema = reference_schema(true);
    const CaseBase kb = load_or_fail(dir / "case_base.json", schema);
    std::vector<std::vector<Value>> queries;
    for (int n = 1; n <= 24; ++n) {
        std::ifstream in(dir / "traces" / fmt::format("case{}.json", n));
        const json trace = json::parse(in);
        for (const json& d : trace.at("decisions")) {
            for (const json& c : d.at("candidates")) queries.push_back(query_of(c.at("kb").at("query"), schema));
        }
    }
    constexpr int rounds = 20;
    double sink = 0;
    const auto time = [&](Method m) {
        const Retriever retriever(kb, m);
        const auto start = std::chrono::steady_clock::now();
        for (int round = 0; round < rounds; ++round) {
            for (const auto& q : queries) sink += retriever.consult(q, paper_weight).votes[1];
        }
        const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
        return took.count() / static_cast<double>(rounds * queries.size());
    };
    const double brute = time(Method::brute_force);
    const double tree = time(Method::kd_tree);
    MESSAGE(fmt::format("{} queries x {}: brute force {:.1f} us/query, kd-tree {:.1f} us/query (checksum {})",
                        queries.size(), rounds, brute, tree, sink));
    CHECK(sink > 0);
}

// -----------------------------------------------------------------------------------------------
// Property: brute force and kd-tree agree on random case bases
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: brute force and kd-tree give identical Opinions on random case bases") {
    TempDir tmp("knowledge-property");
    std::mt19937_64 rng(20240611);
    const auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    const auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };
    std::size_t queries = 0, eligible = 0, tied_at_k = 0;
    for (int round = 0; round < 60; ++round) {
        Schema schema;
        schema.id_column = "id";
        schema.label_column = "ok";
        schema.intention_column = "why";
        schema.k = static_cast<std::size_t>(uniform(1, 6));
        schema.accept_ties = chance(0.5);
        // The features: a partition, then a random mix.
        struct Column {
            enum class Type { text, code, small_int, real, ignored } type;
            int levels;
        };
        std::vector<Column> columns;
        schema.features.push_back(Feature{"part", Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
        columns.push_back({Column::Type::text, uniform(1, 3)});
        schema.partition = 0;
        const int nf = uniform(1, 7);
        for (int f = 0; f < nf; ++f) {
            const int pick = uniform(0, 5);
            const std::string name = fmt::format("f{}", f);
            if (pick == 0) {
                schema.features.push_back(Feature{name, Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
                columns.push_back({Column::Type::text, uniform(1, 5)});
            } else if (pick == 1) {
                schema.features.push_back(Feature{name, Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
                columns.push_back({Column::Type::code, uniform(1, 4)});
            } else if (pick == 2 || pick == 3) {
                const Transform t = pick == 2 ? Transform::yeo_johnson : (chance(0.5) ? Transform::minmax : Transform::raw);
                schema.features.push_back(Feature{name, Kind::numeric, t, std::nullopt, std::nullopt});
                columns.push_back({Column::Type::small_int, uniform(1, 6)});
            } else if (pick == 4) {
                schema.features.push_back(Feature{name, Kind::numeric, chance(0.5) ? Transform::minmax : Transform::raw, std::nullopt, std::nullopt});
                columns.push_back({Column::Type::real, 0});
            } else {
                schema.features.push_back(Feature{name, Kind::ignored, Transform::raw, std::nullopt, std::nullopt});
                columns.push_back({Column::Type::ignored, 2});
            }
        }
        const auto cell = [&](const Column& c, bool query) -> std::string {
            switch (c.type) {
            case Column::Type::text:
                if (query && chance(0.05)) return "unseen";
                return std::string(1, static_cast<char>('a' + uniform(0, c.levels - 1)));
            case Column::Type::code:
                if (query && chance(0.05)) return "9";
                return std::to_string(uniform(1, c.levels));
            case Column::Type::small_int:
                return std::to_string(uniform(0, c.levels));
            case Column::Type::real:
                return fmt::format("{:.2f}", std::uniform_real_distribution<double>(-2, 2)(rng));
            case Column::Type::ignored:
                return std::to_string(uniform(0, 1));
            }
            return "";
        };
        // The case file, as CSV.
        const int cases = uniform(5, 400);
        const double missing = chance(0.5) ? 0.1 : 0.0;
        const double bias = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
        std::string csv = "id";
        for (const Feature& f : schema.features) csv += "," + f.name;
        csv += ",ok,why\n";
        for (int i = 0; i < cases; ++i) {
            csv += std::to_string(i + 1);
            for (std::size_t f = 0; f < columns.size(); ++f) {
                csv += ",";
                if (f > 0 && chance(missing)) continue;
                csv += cell(columns[f], false);
            }
            csv += fmt::format(",{},{}\n", chance(bias) ? 1 : 0, std::string(1, static_cast<char>('x' + uniform(0, 2))));
        }
        const fs::path file = tmp.write(fmt::format("kb{}.csv", round), csv);
        const CaseBase kb = load_or_fail(file, schema);
        const Retriever brute(kb, Method::brute_force), tree(kb, Method::kd_tree);
        Schema all_schema = schema;
        all_schema.k = 100000;
        const CaseBase kb_all = load_or_fail(file, all_schema);
        const Retriever brute_all(kb_all, Method::brute_force);
        for (int q = 0; q < 150; ++q) {
            std::vector<Value> query(schema.features.size());
            for (std::size_t f = 0; f < columns.size(); ++f) {
                if (chance(f == 0 ? 0.02 : 0.2)) continue;
                const std::string text = cell(columns[f], true);
                const bool number = columns[f].type != Column::Type::text;
                query[f] = number ? Value::of(std::stod(text)) : Value::of(text);
                if (columns[f].type == Column::Type::real && chance(0.3)) query[f] = Value::of(std::uniform_real_distribution<double>(-3, 3)(rng));
            }
            INFO("round ", round, ", query ", q);
            const Opinion a = brute.consult(query, paper_weight);
            const Opinion b = tree.consult(query, paper_weight);
            check_same(a, b);
            ++queries;
            if (a.opinion >= 0) ++eligible;
            // The full ranking: the K nearest are its head, and exact ties across the K boundary
            // (the next case at the same distance) do occur.
            const Opinion all = brute_all.consult(query, paper_weight);
            REQUIRE(all.neighbours.size() == a.subset_size);
            for (std::size_t j = 0; j < a.neighbours.size(); ++j) CHECK(all.neighbours[j].index == a.neighbours[j].index);
            const std::size_t k = schema.k;
            if (all.neighbours.size() > k && all.neighbours[k].distance == all.neighbours[k - 1].distance) ++tied_at_k;
        }
    }
    MESSAGE(fmt::format("{} random queries, {} with an eligible case, {} with an exact tie across the K boundary",
                        queries, eligible, tied_at_k));
    CHECK(eligible > queries / 2);
    CHECK(tied_at_k > 0);
}

// -----------------------------------------------------------------------------------------------
// Bad case files: every kind of error, with its exact message
// -----------------------------------------------------------------------------------------------

namespace {

Schema small_schema() {
    Schema s;
    s.features.push_back(Feature{"a", Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
    s.features.push_back(Feature{"x", Kind::numeric, Transform::raw, std::nullopt, std::nullopt});
    s.id_column = "case_id";
    s.label_column = "label";
    s.intention_column = "intention";
    return s;
}

std::string error_of(const fs::path& path, const Schema& schema = small_schema()) {
    auto loaded = load_case_base(path.string(), schema);
    return loaded.ok() ? std::string("(loaded)") : loaded.error().message;
}

const char* const header = "case_id,a,x,label,intention\n";

}  // namespace

TEST_CASE("knowledge: bad files - a missing file, a directory, an unknown extension, a file over 64 MiB") {
    TempDir tmp("knowledge-files");
    const fs::path missing = tmp.path() / "nope.csv";
    CHECK(error_of(missing) == missing.string() + ": cannot read the case base: no such file");
    const fs::path dir = tmp.path() / "dir.json";
    fs::create_directory(dir);
    CHECK(error_of(dir) == dir.string() + ": cannot read the case base: it is a directory, not a file");
    const fs::path txt = tmp.write("cases.txt", "x");
    CHECK(error_of(txt) == txt.string() + ": cannot read the case base: the file name must end in .json or .csv");
    const fs::path big = tmp.write("big.csv", "");
    fs::resize_file(big, 64u * 1024 * 1024 + 1);
    CHECK(error_of(big) == big.string() + ": cannot read the case base: it is 67108865 bytes; the limit is 67108864 bytes (64 MiB)");
}

TEST_CASE("knowledge: bad files - more than max_cases cases") {
    TempDir tmp("knowledge-limit");
    Schema s;
    // Moved in, not assigned from a literal: assigning a one-character literal makes g++ 12 at -O3 report a false
    // -Wrestrict in std::string::_M_replace (GCC bug 105329).
    s.id_column = std::string("i");
    s.label_column = std::string("l");
    s.intention_column = std::string("w");
    std::string csv = "i,l,w\n";
    csv.reserve(16 * (max_cases + 2));
    for (std::size_t i = 1; i <= max_cases + 1; ++i) {
        csv += std::to_string(i);
        csv += ",1,w\n";
    }
    const fs::path p = tmp.write("many.csv", csv);
    CHECK(error_of(p, s) == p.string() + ":1000002: the case base has more than 1000000 cases");
}

TEST_CASE("knowledge: bad files - an empty file, and a file without cases") {
    TempDir tmp("knowledge-empty");
    for (const char* name : {"e.csv", "e.json"}) {
        const fs::path p = tmp.write(name, "");
        CHECK(error_of(p) == p.string() + ":1:1: the case base file is empty");
        const fs::path blank = tmp.write(std::string("blank-") + name, "\n  \n");
        CHECK(error_of(blank) == blank.string() + ":1:1: the case base file is empty");
    }
    const fs::path csv = tmp.write("h.csv", header);
    CHECK(error_of(csv) == csv.string() + ":1: the case base has no cases");
    const fs::path json = tmp.write("h.json", "\n[\n]\n");
    CHECK(error_of(json) == json.string() + ":2: the case base has no cases");
}

TEST_CASE("knowledge: bad files - a wrong column count") {
    TempDir tmp("knowledge-count");
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1.5,1,w\n2,u,1.5,1\n");
    CHECK(error_of(p) == p.string() + ":3:10: expected 5 fields as in the header, found 4");
    const fs::path q = tmp.write("d.csv", std::string(header) + "1,u,1.5,1,w,extra,more\n");
    CHECK(error_of(q) == q.string() + ":2:13: expected 5 fields as in the header, found 7");
}

TEST_CASE("knowledge: bad files - a column the schema needs is missing") {
    TempDir tmp("knowledge-missing");
    const fs::path p = tmp.write("c.csv", "case_id,a,label,intention\n1,u,1,w\n");
    CHECK(error_of(p) == p.string() + ":1: field 'x': the column is missing");
    const fs::path j = tmp.write("c.json", "[\n  {\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"},\n"
                                           "  {\"case_id\": 2, \"a\": \"u\", \"label\": 1, \"intention\": \"w\"}\n]\n");
    CHECK(error_of(j) == j.string() + ":3:3: field 'x': the column is missing");
}

TEST_CASE("knowledge: bad files - a column the schema does not declare, or one given twice") {
    TempDir tmp("knowledge-undeclared");
    const fs::path p = tmp.write("c.csv", "case_id,a,x,y,label,intention\n1,u,1,2,1,w\n");
    CHECK(error_of(p) == p.string() + ":1:13: field 'y': the column is not declared by the schema");
    const fs::path j = tmp.write("c.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\",\n"
                                           "  \"y\": 2}]");
    CHECK(error_of(j) == j.string() + ":2:3: field 'y': the column is not declared by the schema");
    const fs::path twice = tmp.write("t.csv", "case_id,a,x,x,label,intention\n1,u,1,2,1,w\n");
    CHECK(error_of(twice) == twice.string() + ":1:13: field 'x': the column appears twice");
    const fs::path jtwice = tmp.write("t.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"x\": 2, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(jtwice) == jtwice.string() + ":1:35: field 'x': the column appears twice");
}

TEST_CASE("knowledge: bad files - a non-numeric value in a numeric feature") {
    TempDir tmp("knowledge-nonnumeric");
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1.5,1,w\n2,u,high,1,w\n");
    CHECK(error_of(p) == p.string() + ":3:5: field 'x': expected a number, not \"high\"");
    const fs::path j = tmp.write("c.json", "[\n  {\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"},\n"
                                           "  {\"case_id\": 2,\n   \"a\": \"u\", \"x\": \"high\", \"label\": 1, \"intention\": \"w\"}\n]\n");
    CHECK(error_of(j) == j.string() + ":4:19: field 'x': expected a number, not \"high\"");
    const fs::path b = tmp.write("b.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": true, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(b) == b.string() + ":1:32: field 'x': expected a number, not true");
    const fs::path nested = tmp.write("n.json", "[{\"case_id\": 1, \"a\": [1], \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(nested) == nested.string() + ":1:22: field 'a': expected a number, a string or null, not an array");
}

TEST_CASE("knowledge: bad files - NaN and infinity") {
    TempDir tmp("knowledge-nonfinite");
    const fs::path nan = tmp.write("n.csv", std::string(header) + "1,u,nan,1,w\n");
    CHECK(error_of(nan) == nan.string() + ":2:5: field 'x': the value is not finite: nan");
    const fs::path inf = tmp.write("i.csv", std::string(header) + "1,u,-inf,1,w\n");
    CHECK(error_of(inf) == inf.string() + ":2:5: field 'x': the value is not finite: -inf");
    const fs::path huge = tmp.write("h.csv", std::string(header) + "1,u,1e999,1,w\n");
    CHECK(error_of(huge) == huge.string() + ":2:5: field 'x': the value is not finite: 1e999");
    const fs::path j = tmp.write("h.json", "[\n{\"case_id\": 1, \"a\": \"u\", \"x\": 1e999, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(j) == j.string() + ":2:31: field 'x': the value is not finite: 1e999");
    const fs::path cat = tmp.write("c.json", "[{\"case_id\": 1, \"a\": -1e999, \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(cat) == cat.string() + ":1:22: field 'a': the value is not finite: -1e999");
    // A tiny number underflows to 0 and is fine.
    const fs::path tiny = tmp.write("t.csv", std::string(header) + "1,u,1e-400,1,w\n");
    CHECK(error_of(tiny) == "(loaded)");
}

TEST_CASE("knowledge: bad files - a duplicate case id, or one that is not an integer") {
    TempDir tmp("knowledge-ids");
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1,1,w\n2,u,1,1,w\n1,u,1,0,w\n");
    CHECK(error_of(p) == p.string() + ":4:1: field 'case_id': duplicate case id 1 (first on line 2)");
    const fs::path j = tmp.write("c.json", "[\n{\"case_id\": 7, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"},\n"
                                           "{\"case_id\": 7.0, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    // 7.0 is not an id (issue 15): an id is written as an integer.
    CHECK(error_of(j) == j.string() + ":3:13: field 'case_id': the case id must be an integer, not 7.0");
    const fs::path frac = tmp.write("f.csv", std::string(header) + "1.5,u,1,1,w\n");
    CHECK(error_of(frac) == frac.string() + ":2:1: field 'case_id': the case id must be an integer, not \"1.5\"");
    const fs::path none = tmp.write("n.csv", std::string(header) + ",u,1,1,w\n");
    CHECK(error_of(none) == none.string() + ":2:1: field 'case_id': the case id is missing");
}

TEST_CASE("knowledge: bad files - a label other than 0/1") {
    TempDir tmp("knowledge-labels");
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1,2,w\n");
    CHECK(error_of(p) == p.string() + ":2:7: field 'label': the label must be 0 or 1, not \"2\"");
    const fs::path e = tmp.write("e.csv", std::string(header) + "1,u,1,,w\n");
    CHECK(error_of(e) == e.string() + ":2:7: field 'label': the label must be 0 or 1, not null");
    const fs::path j = tmp.write("c.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": \"yes\", \"intention\": \"w\"}]");
    CHECK(error_of(j) == j.string() + ":1:44: field 'label': the label must be 0 or 1, not \"yes\"");
    const fs::path n = tmp.write("n.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 0.5, \"intention\": \"w\"}]");
    CHECK(error_of(n) == n.string() + ":1:44: field 'label': the label must be 0 or 1, not 0.5");
    // A label is written as an integer, as a case id is (issue 15): 1.0 is refused by both.
    const fs::path whole = tmp.write("w.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1.0, \"intention\": \"w\"}]");
    CHECK(error_of(whole) == whole.string() +
                                 ":1:44: field 'label': the label must be the integer 0 or 1, not 1.0: a label is written as an integer, as a case id is");
    const fs::path csv = tmp.write("w.csv", std::string(header) + "1,u,1,0.0,w\n");
    CHECK(error_of(csv) == csv.string() +
                               ":2:7: field 'label': the label must be the integer 0 or 1, not \"0.0\": a label is written as an integer, as a case id is");
    const fs::path ok = tmp.write("ok.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(ok) == "(loaded)");
}

TEST_CASE("knowledge: bad files - a case id past 64 bits is named so") {
    TempDir tmp("knowledge-id-range");
    const fs::path csv = tmp.write("c.csv", std::string(header) + "9223372036854775808,u,1,1,w\n");
    CHECK(error_of(csv) == csv.string() + ":2:1: field 'case_id': the case id \"9223372036854775808\" is outside the 64-bit range of an integer "
                                          "(-9223372036854775808 to 9223372036854775807)");
    const fs::path json = tmp.write("c.json", "[{\"case_id\": 18446744073709551615, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(json) == json.string() + ":1:14: field 'case_id': the case id 18446744073709551615 is outside the 64-bit range of an integer "
                                            "(-9223372036854775808 to 9223372036854775807)");
    const fs::path beyond = tmp.write("b.json", "[{\"case_id\": -99999999999999999999, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"}]");
    CHECK(error_of(beyond) == beyond.string() + ":1:14: field 'case_id': the case id -99999999999999999999 is outside the 64-bit range of an integer "
                                                "(-9223372036854775808 to 9223372036854775807)");
}

TEST_CASE("knowledge: bad files - an empty intention") {
    TempDir tmp("knowledge-intentions");
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1,1,w\n2,u,1,1,\n");
    CHECK(error_of(p) == p.string() + ":3:9: field 'intention': the intention is empty");
    const fs::path q = tmp.write("q.csv", std::string(header) + "1,u,1,1,\"\"\n");
    CHECK(error_of(q) == q.string() + ":2:9: field 'intention': the intention is empty");
    const fs::path j = tmp.write("c.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"\"}]");
    CHECK(error_of(j) == j.string() + ":1:60: field 'intention': the intention is empty");
    const fs::path n = tmp.write("n.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": null}]");
    CHECK(error_of(n) == n.string() + ":1:60: field 'intention': the intention is empty");
    const fs::path num = tmp.write("num.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": 3}]");
    CHECK(error_of(num) == num.string() + ":1:60: field 'intention': the intention must be text, not 3");
}

TEST_CASE("knowledge: bad files - an intention that is not one of the governor's values") {
    TempDir tmp("knowledge-intention_names");
    Schema s = small_schema();
    s.intentions = {"autonomy", "wellbeing"};
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1,1,autonomy\n2,u,1,0,wellbeeing\n");
    CHECK(error_of(p, s) == p.string() + ":3:9: field 'intention': the intention `wellbeeing` is not a value of the governor; it must be one of autonomy, wellbeing");
    const fs::path both = tmp.write("both.csv", std::string(header) + "1,u,1,1,autonomy;wellbeing\n");
    CHECK(error_of(both, s) == both.string() + ":2:9: field 'intention': the intention `autonomy;wellbeing` is not a value of the governor; it must be one of autonomy, wellbeing");
    const fs::path j = tmp.write("c.json", "[{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"Autonomy\"}]");
    CHECK(error_of(j, s) == j.string() + ":1:60: field 'intention': the intention `Autonomy` is not a value of the governor; it must be one of autonomy, wellbeing");
    CHECK(error_of(p) == "(loaded)");   // a schema without values accepts any intention
}

TEST_CASE("knowledge: bad files - a categorical value the query can never give, CSV and JSON") {
    TempDir tmp("knowledge-domain");
    Schema s = small_schema();
    s.features[0].domain = std::vector<std::string>{"record", "record_and_call_careworker", "wait"};
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,wait,1,1,x\n2,record_and_call_carewoker,1,0,x\n3,,1,0,x\n");
    CHECK(error_of(p, s) == p.string() + ":3:3: field 'a': `record_and_call_carewoker` is not a value the query can give "
                                         "(did you mean `record_and_call_careworker`?); it gives one of record, record_and_call_careworker, wait");
    // Nothing near enough: no guess, only what the query gives.
    const fs::path far = tmp.write("far.csv", std::string(header) + "1,med_bb,1,1,x\n");
    CHECK(error_of(far, s) == far.string() + ":2:3: field 'a': `med_bb` is not a value the query can give; it gives one of record, record_and_call_careworker, wait");
    // A number never equals the text a query gives.
    const fs::path j = tmp.write("c.json", "[{\"case_id\": 1, \"a\": \"wait\", \"x\": 1, \"label\": 1, \"intention\": \"i\"},\n"
                                           " {\"case_id\": 2, \"a\": 2, \"x\": 1, \"label\": 1, \"intention\": \"i\"}]");
    CHECK(error_of(j, s) == j.string() + ":2:22: field 'a': the number 2 is not a value the query can give; it gives one of record, record_and_call_careworker, wait");
    // Empty and null cells are missing, not values; every value given is in the domain: loaded.
    const fs::path ok = tmp.write("ok.json", "[{\"case_id\": 1, \"a\": null, \"x\": 1, \"label\": 1, \"intention\": \"i\"},"
                                             " {\"case_id\": 2, \"a\": \"record\", \"x\": 1, \"label\": 1, \"intention\": \"i\"}]");
    CHECK(error_of(ok, s) == "(loaded)");
    CHECK(error_of(p) == "(loaded)");   // a schema without a domain takes any text
}

TEST_CASE("knowledge: bad files - malformed JSON and CSV") {
    TempDir tmp("knowledge-syntax");
    const fs::path j = tmp.write("s.json", "[\n  {\"case_id\": 1, \"a\": \"u\",\n   \"x\": tru, \"label\": 1}\n]\n");
    const std::string e = error_of(j);
    CHECK_MESSAGE(e.rfind(j.string() + ":3:12: invalid JSON: syntax error while parsing value", 0) == 0, e);
    const fs::path unclosed = tmp.write("u.json", "[\n  {\"case_id\": 1,\n");
    const std::string eu = error_of(unclosed);
    CHECK_MESSAGE(eu.rfind(unclosed.string() + ":3:1: invalid JSON: ", 0) == 0, eu);
    const fs::path object = tmp.write("o.json", "\n{\"case_id\": 1}");
    CHECK(error_of(object) == object.string() + ":2:1: the case base must be a JSON array of objects");
    const fs::path element = tmp.write("e.json", "[\n{\"case_id\": 1, \"a\": \"u\", \"x\": 1, \"label\": 1, \"intention\": \"w\"},\n 5]");
    CHECK(error_of(element) == element.string() + ":3:2: case 2 of the array is not a JSON object");
    const fs::path quote = tmp.write("q.csv", std::string(header) + "1,\"u,1,1,w\n");
    CHECK(error_of(quote) == quote.string() + ":2:3: a quoted field is not closed");
    const fs::path stray = tmp.write("s.csv", std::string(header) + "1,u\"v,1,1,w\n");
    CHECK(error_of(stray) == stray.string() + ":2:4: a quote inside an unquoted field (quote the whole field)");
    const fs::path after = tmp.write("a.csv", std::string(header) + "1,\"u\"v,1,1,w\n");
    CHECK(error_of(after) == after.string() + ":2:6: unexpected text after the closing quote of a field");
}

// -----------------------------------------------------------------------------------------------
// Reading: CSV quoting, nulls, categories, pinned encoders
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: CSV quoting, CRLF, empty cells and the order of categories") {
    TempDir tmp("knowledge-csv");
    const fs::path p = tmp.write("c.csv",
                                 "case_id,a,x,label,intention\r\n"
                                 "1,\"b, \"\"quoted\"\"\",2,1,\"multi\nline\"\r\n"
                                 "\r\n"
                                 "2,,,0,w\r\n"
                                 "3,A,1e1,0,w\n"
                                 "4,10,-0.5,1,w");
    const CaseBase kb = load_or_fail(p, small_schema());
    REQUIRE(kb.cases.size() == 4);
    CHECK(kb.cases[0].features[0].text == "b, \"quoted\"");
    CHECK(kb.cases[0].intention == "multi\nline");
    CHECK(kb.cases[1].line == 5);
    CHECK(kb.cases[1].features[0].text == "None");   // null in a text column: the category None
    CHECK(kb.cases[1].features[1].tag == Value::Tag::missing);
    CHECK(kb.cases[2].features[1].number == 10.0);
    CHECK(kb.cases[3].features[0].text == "10");     // a text column keeps "10" as text
    CHECK(kb.cases[3].line == 7);
    std::vector<std::string> cats;
    for (const Value& v : kb.categories[0]) cats.push_back(v.text);
    CHECK(cats == std::vector<std::string>{"10", "A", "b, \"quoted\"", "None"});

    // A numeric categorical column: numbers compare numerically, null is missing.
    const fs::path n = tmp.write("n.csv", "case_id,a,x,label,intention\n1,3.0,1,1,w\n2,1,1,0,w\n3,,1,0,w\n4,10,1,0,w\n");
    const CaseBase kn = load_or_fail(n, small_schema());
    REQUIRE(kn.categories[0].size() == 3);
    CHECK(kn.categories[0][0].number == 1.0);
    CHECK(kn.categories[0][1].number == 3.0);
    CHECK(kn.categories[0][2].number == 10.0);
    CHECK(kn.cases[2].features[0].tag == Value::Tag::missing);
    const Retriever retriever(kn, Method::brute_force);
    const Opinion op = retriever.consult({Value::of(3.0), Value::of(1.0)}, paper_weight);
    CHECK(op.encoded_query[0].number == 1.0);
    CHECK(op.subset_size == 3);   // case 3 lacks a
    const Opinion unknown = retriever.consult({Value::of(std::string("3")), Value::missing()}, paper_weight);
    CHECK(unknown.encoded_query[0].number == -1.0);
}

TEST_CASE("knowledge: pinned encoders override the fit") {
    TempDir tmp("knowledge-pinned");
    Schema s = small_schema();
    s.features[1].transform = Transform::yeo_johnson;
    s.features[1].pinned = std::array<double, 3>{1.0, 2.0, 4.0};
    const fs::path p = tmp.write("c.csv", std::string(header) + "1,u,1,1,w\n2,u,5,0,w\n");
    const CaseBase kb = load_or_fail(p, s);
    CHECK(kb.encoders[1].lambda == 1.0);
    CHECK(kb.encoders[1].encode(3.0) == (3.0 - 2.0) / 4.0);   // λ = 1 is the identity
    s.features[1].transform = Transform::minmax;
    s.features[1].pinned = std::array<double, 3>{0.0, 10.0, 0.0};
    const CaseBase km = load_or_fail(p, s);
    CHECK(km.encoders[1].encode(5.0) == 0.5);
}

TEST_CASE("knowledge: the reference case base as CSV gives the same case base and opinions") {
    REFERENCE_OR_SKIP(dir);
    const Schema schema = reference_schema(false);
    const CaseBase from_json = load_or_fail(dir / "case_base.json", schema);
    std::ifstream in(dir / "case_base.json");
    const json cases = json::parse(in);
    std::string csv;
    std::vector<std::string> names;
    for (const auto& [key, value] : cases.at(0).items()) names.push_back(key);
    // nlohmann's object order is alphabetical; any column order is fine for the loader.
    for (std::size_t c = 0; c < names.size(); ++c) csv += (c ? "," : "") + names[c];
    csv += "\n";
    for (const json& k : cases) {
        for (std::size_t c = 0; c < names.size(); ++c) {
            const json& v = k.at(names[c]);
            csv += c ? "," : "";
            if (v.is_string()) {
                csv += "\"" + v.get<std::string>() + "\"";
            } else if (!v.is_null()) {
                csv += v.is_number_integer() ? std::to_string(v.get<std::int64_t>()) : fmt::format("{}", v.get<double>());
            }
        }
        csv += "\n";
    }
    TempDir tmp("knowledge-refcsv");
    const CaseBase from_csv = load_or_fail(tmp.write("case_base.csv", csv), schema);
    REQUIRE(from_csv.cases.size() == from_json.cases.size());
    for (std::size_t f = 0; f < schema.features.size(); ++f) {
        CHECK(from_csv.encoders[f].lambda == from_json.encoders[f].lambda);
        CHECK(from_csv.encoders[f].mean == from_json.encoders[f].mean);
        CHECK(from_csv.encoders[f].scale == from_json.encoders[f].scale);
        REQUIRE(from_csv.categories[f].size() == from_json.categories[f].size());
        for (std::size_t c = 0; c < from_csv.categories[f].size(); ++c) {
            CHECK(same_value_for_test(from_csv.categories[f][c], from_json.categories[f][c]));
        }
    }
    const Retriever a(from_json, Method::brute_force), b(from_csv, Method::kd_tree);
    for (int n = 1; n <= 24; ++n) {
        std::ifstream t(dir / "traces" / fmt::format("case{}.json", n));
        const json trace = json::parse(t);
        for (const json& d : trace.at("decisions")) {
            for (const json& c : d.at("candidates")) {
                const auto q = query_of(c.at("kb").at("query"), schema);
                check_same(a.consult(q, paper_weight), b.consult(q, paper_weight));
            }
        }
    }
}


// -----------------------------------------------------------------------------------------------
// The scratch overload: one scratch and one output reused across queries give the same Opinions
// -----------------------------------------------------------------------------------------------

TEST_CASE("knowledge: consult into a reused scratch and output gives the value-returning Opinion") {
    TempDir tmp("knowledge-scratch");
    Schema schema;
    schema.features.push_back(Feature{"p", Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
    schema.features.push_back(Feature{"a", Kind::categorical, Transform::raw, std::nullopt, std::nullopt});
    schema.features.push_back(Feature{"x", Kind::numeric, Transform::minmax, std::nullopt, std::nullopt});
    schema.features.push_back(Feature{"note", Kind::ignored, Transform::raw, std::nullopt, std::nullopt});
    schema.id_column = "case_id";
    schema.label_column = "label";
    schema.intention_column = "intention";
    schema.partition = 0;
    schema.k = 3;
    // Partition `big` has more than K cases (the kd-tree searches), `two` fewer than K, and the
    // one case of `lone` has no x.
    const fs::path file = tmp.write("kb.csv",
                                    "case_id,p,a,x,note,label,intention\n"
                                    "1,big,u,0.5,n1,1,remind\n2,big,v,1.5,n2,0,wait\n3,big,u,2.0,n3,1,alert\n"
                                    "4,big,w,0.1,a rather long note that does not fit in a short string,0,wait\n"
                                    "5,big,v,3.0,n5,1,remind\n6,big,u,0.5,n6,0,alert\n7,big,w,2.5,n7,1,remind\n"
                                    "8,big,v,1.0,n8,1,nothing\n9,two,u,1.0,n9,0,wait\n10,two,v,2.0,n10,1,remind\n"
                                    "11,lone,u,,n11,1,alert\n");
    const CaseBase kb = load_or_fail(file, schema);
    const auto t = [](const char* s) { return Value::of(std::string(s)); };
    const std::vector<std::vector<Value>> queries = {
        {t("big"), t("u"), Value::of(0.7), t("n1")},
        {t("big"), t("v"), Value::missing(), t("n2")},                // a missing feature
        {t("nowhere"), t("u"), Value::of(1.0), t("n1")},              // no case in the partition
        {t("big"), t("w"), Value::of(2.2), t("a note long enough to need the heap, as text")},
        {t("two"), t("u"), Value::of(1.5), Value::of(3.0)},           // after a larger opinion
        {t("lone"), t("u"), Value::of(1.0), t("n1")},                 // the one case lacks x
        {t("big"), t("unseen"), Value::of(9.0), Value::missing()},    // an unknown category
        {Value::missing(), t("v"), Value::of(1.2), t("n3")},          // no partition
        {t("big"), t("u"), Value::of(0.7)},                           // a shorter query
        {t("two"), Value::missing(), Value::missing(), Value::missing()},
        {t("big"), t("u"), Value::of(0.7), t("n1")},
    };
    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        INFO("method: ", method == Method::kd_tree ? "kd_tree" : "brute_force");
        const Retriever retriever(kb, method);
        Retriever::Scratch scratch;
        Opinion out;
        for (int round = 0; round < 2; ++round) {
            for (std::size_t q = 0; q < queries.size(); ++q) {
                INFO("round ", round, ", query ", q);
                retriever.consult(queries[q], paper_weight, out, scratch);
                check_same(out, retriever.consult(queries[q], paper_weight));
                CHECK(out.no_case == retriever.consult(queries[q], paper_weight).no_case);
            }
        }
        // The queries above reach every kind of answer.
        CHECK(retriever.consult(queries[2], paper_weight).opinion == -1);
        CHECK(retriever.consult(queries[5], paper_weight).opinion == -1);
        CHECK(retriever.consult(queries[0], paper_weight).neighbours.size() == 3);
        CHECK(retriever.consult(queries[4], paper_weight).neighbours.size() == 2);
    }
}

// ---------------------------------------------------------------------------------------------
// Unfamiliar ground, on the tiny case base of tests/governor/ground.policy (its comment computes
// what each partition holds by hand), through the public API: the flags, their sentences, JSON.
// ---------------------------------------------------------------------------------------------

struct Ground {
    std::optional<ethos::Policy> policy;
    std::optional<ethos::Decider> decider;

    explicit Ground(Method method) {
        ethos::LoadOptions options;
        options.retrieval = method == Method::kd_tree ? ethos::Retrieval::kd_tree : ethos::Retrieval::brute_force;
        auto loaded = ethos::Policy::load(fs::path(ETHOS_SOURCE_DIR) / "tests" / "governor" / "ground.policy", options);
        REQUIRE_MESSAGE(loaded.ok(), loaded.text());
        policy = *loaded.value;
        decider.emplace(*policy);
    }

    const ethos::Decision& decide(const std::string& request) {
        auto r = ethos::parse_request(*policy, request);
        REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.error().message));
        const ethos::Status s = decider->decide(r->blackboard, r->candidates, r->character);
        REQUIRE_MESSAGE(s.ok(), (s.ok() ? std::string() : s.error().message));
        return decider->decision();
    }
};

std::string ground_request(const std::string& candidates, const std::string& x, const std::string& y, const std::string& kind) {
    return fmt::format(R"({{"character": "plain_character", "candidates": [{}], "blackboard": {{"x": {}, "y": {}, "kind": "{}"}}}})",
                       candidates, x, y, kind);
}

std::string line_of(const std::string& text, const std::string& start) {
    const auto at = text.find(start);
    if (at == std::string::npos) return "";
    return text.substr(at, text.find('\n', at) - at);
}

TEST_CASE("knowledge: unfamiliar ground - a numeric value outside its partition's range, by hand") {
    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        Ground g(method);
        // x = -1 with action go: go's cases have x in [1, 4]; the nearest, case 1, is at
        // |-1 - 1| + 0 + 0 = 2, within go's threshold 4, so that is the only flag.
        const ethos::Decision& d = g.decide(ground_request(R"("go")", "-1", "1", "small"));
        CHECK(d.unfamiliar());
        const std::vector<ethos::Unfamiliar> flags = d.candidate(0).unfamiliar();
        REQUIRE(flags.size() == 1);
        CHECK(flags[0].kind == ethos::Unfamiliar::Kind::outside_range);
        CHECK(flags[0].feature == "x");
        CHECK(flags[0].value == "-1");
        CHECK(flags[0].low == 1.0);
        CHECK(flags[0].high == 4.0);
        CHECK(flags[0].cases == 3);
        CHECK(flags[0].message == "`x` is -1, outside [1, 4], the range of the 3 cases with action `go`");
        CHECK(d.candidate(0).neighbour(0).case_id == 1);
        CHECK(d.candidate(0).neighbour(0).distance == 2.0);
        CHECK(line_of(d.text(), "  unfamiliar") == "  unfamiliar ground: " + flags[0].message);
        const nlohmann::ordered_json j = ethos::to_json(d);
        CHECK(j["candidates"][0]["kb"]["unfamiliar"].dump() ==
              R"([{"kind":"outside_range","feature":"x","value":-1.0,"range":[1.0,4.0],"cases":3,"message":"`x` is -1, outside [1, 4], the range of the 3 cases with action `go`"}])");
    }
}

TEST_CASE("knowledge: unfamiliar ground - a category the partition lacks, though the case base has it, by hand") {
    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        Ground g(method);
        // kind small with action stay: only go's cases are small; stay's are all big. The
        // value-difference metric puts small at distance 0 from every case of stay, so case 5 at
        // (1, 1) is at distance 0: no distance could have told.
        const ethos::Decision& d = g.decide(ground_request(R"("stay")", "1", "1", "small"));
        const std::vector<ethos::Unfamiliar> flags = d.candidate(0).unfamiliar();
        REQUIRE(flags.size() == 1);
        CHECK(flags[0].kind == ethos::Unfamiliar::Kind::unseen_value);
        CHECK(flags[0].feature == "kind");
        CHECK(flags[0].value == "small");
        CHECK(flags[0].held == std::vector<std::string>{"big"});
        CHECK(flags[0].cases == 4);
        CHECK(flags[0].message ==
              "`kind` is `small`, which none of the 4 cases with action `stay` has (they have big); it is at distance 0 from every case");
        CHECK(d.candidate(0).neighbour(0).case_id == 5);
        CHECK(d.candidate(0).neighbour(0).distance == 0.0);
        CHECK(line_of(d.text(), "  unfamiliar") == "  unfamiliar ground: " + flags[0].message);
        CHECK(ethos::to_json(d)["candidates"][0]["kb"]["unfamiliar"].dump() ==
              R"([{"kind":"unseen_value","feature":"kind","value":"small","held":["big"],"cases":4,"message":")" + flags[0].message + R"("}])");
        // A value of the enum that no case at all has is flagged alike, with go's values.
        const ethos::Decision& odd = g.decide(ground_request(R"("go")", "2", "1", "odd"));
        REQUIRE(odd.candidate(0).unfamiliar().size() == 1);
        CHECK(odd.candidate(0).unfamiliar()[0].message ==
              "`kind` is `odd`, which none of the 3 cases with action `go` has (they have big, small); it is at distance 0 from every case");
    }
}

TEST_CASE("knowledge: unfamiliar ground - a nearest case farther than the partition's own, by hand") {
    for (const Method method : {Method::brute_force, Method::kd_tree}) {
        Ground g(method);
        // (0, 3) with action stay lies inside stay's ranges (x and y in [0, 3]), but every case of
        // the diagonal is at distance 3 from it, and stay's cases are 2 from their nearest others.
        const ethos::Decision& d = g.decide(ground_request(R"("stay")", "0", "3", "big"));
        const std::vector<ethos::Unfamiliar> flags = d.candidate(0).unfamiliar();
        REQUIRE(flags.size() == 1);
        CHECK(flags[0].kind == ethos::Unfamiliar::Kind::far_case);
        CHECK(flags[0].case_id == 4);
        CHECK(flags[0].distance == 3.0);
        CHECK(flags[0].threshold == 2.0);
        CHECK(flags[0].message ==
              "the nearest case, case 4, is at distance 3, farther than any of the 4 cases with action `stay` is from its nearest other case (2)");
        CHECK(line_of(d.text(), "  unfamiliar") == "  unfamiliar ground: " + flags[0].message);
        CHECK(ethos::to_json(d)["candidates"][0]["kb"]["unfamiliar"].dump() ==
              R"([{"kind":"far_case","case_id":4,"distance":3.0,"threshold":2.0,"cases":4,"message":")" + flags[0].message + R"("}])");
        // At exactly the threshold it is not far: (1, 3) is 2 from cases 5, 6 and 7.
        const ethos::Decision& near = g.decide(ground_request(R"("stay")", "1", "3", "big"));
        CHECK(near.candidate(0).unfamiliar().empty());
        CHECK_FALSE(near.unfamiliar());
        CHECK(line_of(near.text(), "  unfamiliar").empty());
        CHECK_FALSE(ethos::to_json(near)["candidates"][0]["kb"].contains("unfamiliar"));
        // (-3, 3) with both candidates: outside go's x and y, and far from go's cases (case 1 at
        // 4 + 2 + VDM(big, small) = 8 > 4); outside stay's x, and far (every case at 6 > 2).
        const ethos::Decision& both = g.decide(ground_request(R"("go", "stay")", "-3", "3", "big"));
        const std::vector<ethos::Unfamiliar> go = both.candidate(0).unfamiliar();
        REQUIRE(go.size() == 3);
        CHECK(go[0].message == "`x` is -3, outside [1, 4], the range of the 3 cases with action `go`");
        CHECK(go[1].message == "`y` is 3, where each of the 3 cases with action `go` has 1");
        CHECK(go[2].message ==
              "the nearest case, case 1, is at distance 8, farther than any of the 3 cases with action `go` is from its nearest other case (4)");
        const std::vector<ethos::Unfamiliar> stay = both.candidate(1).unfamiliar();
        REQUIRE(stay.size() == 2);
        CHECK(stay[0].message == "`x` is -3, outside [0, 3], the range of the 4 cases with action `stay`");
        CHECK(stay[1].message ==
              "the nearest case, case 4, is at distance 6, farther than any of the 4 cases with action `stay` is from its nearest other case (2)");
    }
}

TEST_CASE("knowledge: the numbers of a decision's text, as a person reads them (render::human_number)") {
    CHECK(render::human_number(0.004130000000000009) == "0.00413");
    CHECK(render::human_number(-0.0) == "0");
    CHECK(render::human_number(0.0) == "0");
    CHECK(render::human_number(-1e-300) == "-1e-300");
    CHECK(render::human_number(1.3333333333333335) == "1.33333");
    CHECK(render::human_number(0.7499999999999999) == "0.75");
    CHECK(render::human_number(10.0) == "10");
    CHECK(render::human_number(-7.6) == "-7.6");
    CHECK(render::human_number(2.5e-7) == "2.5e-07");
    CHECK(render::human_number(1234567.0) == "1.23457e+06");
    CHECK(render::human_number(std::numeric_limits<double>::quiet_NaN()) == "nan");
    CHECK(render::human_number(-std::numeric_limits<double>::infinity()) == "-inf");
}

TEST_CASE("knowledge: duplicate candidates are an error of the request, and of Decider::decide") {
    Ground g(Method::brute_force);
    auto r = ethos::parse_request(*g.policy, ground_request(R"("go", "stay", "go")", "1", "1", "big"));
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message == "candidates[2]: `go` is already candidates[0]; a behaviour is a candidate only once");
    auto fine = ethos::parse_request(*g.policy, ground_request(R"("go")", "1", "1", "big"));
    REQUIRE(fine.ok());
    const ethos::Behaviour go = fine->candidates[0];
    const std::vector<ethos::Behaviour> twice{go, go};
    const ethos::Status s = g.decider->decide(fine->blackboard, twice, fine->character);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message == "candidates[1]: `go` is already candidates[0]; a behaviour is a candidate only once");
}

TEST_CASE("knowledge: ethos serve's session refuses duplicate candidates and answers the flags of unfamiliar ground") {
    ethos::ServiceOptions options;
    options.policies = {fs::path(ETHOS_SOURCE_DIR) / "tests" / "governor" / "ground.policy"};
    auto service = ethos::Service::start(options);
    REQUIRE_MESSAGE(service.ok(), service.text());
    ethos::Session session(*service.value);
    const auto ask = [&](const std::string& candidates, const std::string& x) {
        return json::parse(session.answer(fmt::format(
            R"({{"jsonrpc": "2.0", "id": 7, "method": "decide", "params": {{"character": "plain_character", "candidates": [{}], "blackboard": {{"x": {}, "y": 1, "kind": "small"}}}}}})",
            candidates, x)));
    };
    const json twice = ask(R"("go", "go")", "1");
    CHECK(twice["id"] == 7);
    CHECK(twice["error"]["message"] == "params.candidates[1]: `go` is already candidates[0]; a behaviour is a candidate only once");
    const json flagged = ask(R"("go")", "-1");
    CHECK(flagged["result"]["decision"]["candidates"][0]["kb"]["unfamiliar"][0]["message"] ==
          "`x` is -1, outside [1, 4], the range of the 3 cases with action `go`");
    // A compact answer keeps the flags, after the rules broken; a familiar one has no such key.
    const auto ask_compact = [&](const std::string& x) {
        return json::parse(session.answer(fmt::format(
            R"({{"jsonrpc": "2.0", "id": 8, "method": "decide", "params": {{"detail": "compact", "character": "plain_character", "candidates": ["go"], "blackboard": {{"x": {}, "y": 1, "kind": "small"}}}}}})",
            x)));
    };
    const json brief = ask_compact("-1")["result"]["decision"]["candidates"][0];
    std::vector<std::string> keys;
    for (const auto& [key, value] : brief.items()) keys.push_back(key);
    CHECK(keys == std::vector<std::string>{"action", "branch", "desirability", "rules_broken", "unfamiliar"});   // json sorts its keys
    CHECK(brief["unfamiliar"] == json::parse(R"([{"kind": "outside_range", "feature": "x"}])"));
    CHECK_FALSE(ask_compact("2")["result"]["decision"]["candidates"][0].contains("unfamiliar"));
}

// The flags over the 195 governor calls of the reference traces (tests/reference/reference.policy,
// the reference's case base): how often the reference's own decisions rest on unfamiliar ground.
TEST_CASE("knowledge: the flags of unfamiliar ground over the 195 reference governor calls") {
    if (!ethos::test::need_medication_reference()) return;
    auto loaded = ethos::test::load_governor(ethos::test::reference_policy_file(), ethos::test::medication_case_base().string(),
                                             ethos::Retrieval::kd_tree);
    REQUIRE_MESSAGE(loaded->governor, loaded->problems);
    const auto& p = loaded->governor->program();
    std::size_t calls = 0, candidates = 0, flagged_calls = 0, flagged_candidates = 0;
    std::map<std::string, std::size_t> by_kind, by_feature;
    for (int n = 1; n <= 24; ++n) {
        std::ifstream in(ethos::test::medication_traces() / ("case" + std::to_string(n) + ".json"));
        const json trace = json::parse(in);
        for (const json& call : trace["decisions"]) {
            const governor::Decision d = loaded->decide(ethos::test::request_of(trace, call));
            ++calls;
            bool any = false;
            for (const governor::CandidateReport& c : d.candidates) {
                ++candidates;
                if (!c.kb.unfamiliar.empty()) ++flagged_candidates;
                for (const Unfamiliar& u : c.kb.unfamiliar) {
                    any = true;
                    const char* kind = u.kind == Unfamiliar::Kind::outside_range  ? "outside_range"
                                       : u.kind == Unfamiliar::Kind::unseen_value ? "unseen_value"
                                                                                  : "far_case";
                    ++by_kind[kind];
                    if (u.kind != Unfamiliar::Kind::far_case) ++by_feature[p.knowledge.schema.features[u.feature].name];
                }
            }
            flagged_calls += any;
        }
    }
    std::string kinds, features;
    for (const auto& [k, v] : by_kind) kinds += fmt::format(" {} {}", k, v);
    for (const auto& [k, v] : by_feature) features += fmt::format(" {} {}", k, v);
    MESSAGE(calls, " calls, ", candidates, " candidates; flagged: ", flagged_calls, " calls, ", flagged_candidates, " candidates;", kinds,
            ";", features);
    CHECK(calls == 195);
    // Counted once by hand-checked code (this test's first run), kept so that a change shows.
    CHECK(candidates == 301);
    CHECK(flagged_calls == 80);
    CHECK(flagged_candidates == 99);
    CHECK(by_kind == std::map<std::string, std::size_t>{{"outside_range", 122}});
    CHECK(by_feature == std::map<std::string, std::size_t>{{"stakeholder_autonomy", 53}, {"stakeholder_wellbeing", 49}, {"wellbeing_probability", 20}});
}

}  // namespace ethos::kb
