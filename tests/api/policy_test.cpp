// The shipped policies load from disk, and say what they declare.
#include "support.hpp"

namespace ethos::api_test {
namespace {

const std::vector<std::string> medication_inputs{"reminder", "instruction", "took_meds", "missed",
                                                 "time_since_reminder", "timer_medicine", "time_of_day"};
const std::vector<std::string> medication_behaviours{"remind_medication", "snooze", "acknowledge", "followup", "record",
                                                     "record_and_call_careworker"};

void check_medication(const Policy& p) {
    CHECK(p.inputs() == medication_inputs);
    CHECK(p.behaviours() == medication_behaviours);
    CHECK(p.characters() == std::vector<std::string>{"a", "ar", "arw", "wr"});
    CHECK(p.traits() == std::vector<std::string>{"wellbeing", "autonomy", "risk_propensity"});
    CHECK(p.values() == std::vector<std::string>{"autonomy", "wellbeing"});
    for (std::uint32_t i = 0; i < medication_behaviours.size(); ++i) CHECK(p.behaviour_name(Behaviour{i}) == medication_behaviours[i]);
    CHECK_FALSE(p.knowledge_error());
    // The paper's characters, (C_w, C_au, C_rp).
    CHECK(must(p.character("a")).traits == std::vector<double>{0, 9, 1});
    CHECK(must(p.character("ar")).traits == std::vector<double>{0, 9, 9});
    CHECK(must(p.character("arw")).traits == std::vector<double>{4, 7, 5});
    CHECK(must(p.character("wr")).traits == std::vector<double>{9, 0, 9});
    CHECK(must(p.character("arw")).name == "arw");
}

}  // namespace

TEST_CASE("api: tests/reference/reference.policy loads from disk with the reference's case base and declares the medication domain") {
    if (!need_medication_reference()) return;
    LoadOptions o;
    o.case_base = test::medication_case_base();
    const Loaded<Policy> loaded = Policy::load(test::reference_policy_file(), o);
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    CHECK_MESSAGE(loaded.problems.empty(), loaded.text());
    CHECK(loaded.value->name() == "reference_governor");
    check_medication(*loaded.value);
}

TEST_CASE("api: policies/facility.policy loads from disk, with brute-force retrieval too") {
    for (Retrieval r : {Retrieval::kd_tree, Retrieval::brute_force}) {
        LoadOptions o;
        o.retrieval = r;
        const Loaded<Policy> loaded = Policy::load(source_dir() / "policies" / "facility.policy", o);
        REQUIRE_MESSAGE(loaded.ok(), loaded.text());
        CHECK(loaded.value->name() == "facility_governor");
        check_medication(*loaded.value);
    }
}

TEST_CASE("api: the same policy given as text loads as from disk (imports resolved against the root's name)") {
    std::vector<Source> sources;
    for (const char* f : {"facility.policy", "characters.policy", "medication/domain.policy", "medication/utilities.policy",
                          "medication/rules.policy"}) {
        const std::filesystem::path path = source_dir() / "policies" / f;
        sources.push_back({path.string(), read_text(path)});
    }
    const Loaded<Policy> loaded = Policy::load(std::move(sources));
    REQUIRE_MESSAGE(loaded.ok(), loaded.text());
    check_medication(*loaded.value);
}

TEST_CASE("api: a case base that cannot be read is a load problem, or with require_knowledge = false the rules decide alone") {
    const std::filesystem::path missing = source_dir() / "policies" / "cases" / "no_such_cases.csv";
    LoadOptions o;
    o.case_base = missing;
    const Loaded<Policy> strict = Policy::load(source_dir() / "policies" / "facility.policy", o);
    REQUIRE_FALSE(strict.ok());
    REQUIRE(strict.problems.size() == 1);
    // Placed at the case file (E0920), as every problem of a case base is.
    CHECK(strict.problems[0].code == "E0920");
    CHECK(strict.problems[0].at.file == missing.string());
    CHECK(strict.problems[0].at.line == 0);
    CHECK(strict.problems[0].message == "cannot read the case base: no such file");
    CHECK(strict.problems[0].text == missing.string() + ": error[E0920]: cannot read the case base: no such file\n");

    o.require_knowledge = false;
    const Loaded<Policy> lax = Policy::load(source_dir() / "policies" / "facility.policy", o);
    REQUIRE_MESSAGE(lax.ok(), lax.text());
    REQUIRE(lax.value->knowledge_error());
    CHECK(*lax.value->knowledge_error() == missing.string() + ": " + strict.problems[0].message);

    // It still decides: with no knowledge base every candidate has no opinion.
    const Policy& p = *lax.value;
    const Handles h(p);
    Blackboard bb(p);
    h.fill_idle(bb);
    Decider d(p);
    const Behaviour remind = h.behaviours.at("remind_medication");
    must_ok(d.decide(bb, std::span<const Behaviour>(&remind, 1), must(p.character("arw"))));
    REQUIRE(d.decision().size() == 1);
    CHECK(d.decision().candidate(0).opinion() == -1);
    CHECK(d.decision().candidate(0).neighbour_count() == 0);
    CHECK(d.decision().executed() == 0);
}

}  // namespace ethos::api_test

namespace ethos::api_test {

TEST_CASE("api: LoadOptions::governor picks a governor, and an unknown one is a load problem naming those there are") {
    LoadOptions o;
    o.governor = "facility_governor";
    CHECK(load_policy(source_dir() / "policies" / "facility.policy", o).name() == "facility_governor");
    o.governor = "nope";
    const std::filesystem::path file = source_dir() / "policies" / "facility.policy";
    const Loaded<Policy> loaded = Policy::load(file, o);
    REQUIRE_FALSE(loaded.ok());
    REQUIRE(loaded.problems.size() == 1);
    CHECK(loaded.problems[0].code.empty());
    CHECK(loaded.problems[0].message == "there is no governor named `nope`; the program has facility_governor");
    CHECK(loaded.text() == file.string() + ": error: there is no governor named `nope`; the program has facility_governor\n");
}

TEST_CASE("api: a Decider that has not decided yet has an empty decision") {
    Decider d(facility_policy());
    CHECK(d.decision().size() == 0);
    CHECK(d.decision().recommended().empty());
}

// Before the first decide a Decision is empty (it once indexed the executed candidate of no candidates).
TEST_CASE("api: a Decision of a decider that has not decided is empty") {
    Decider d(facility_policy());
    CHECK(d.decision().empty());
    CHECK(d.decision().text() == "");
    CHECK(to_json(d.decision()).is_null());
    CHECK_FALSE(d.decision().executed_behaviour().has_value());
    CHECK(d.decision().recommended().empty());
}

}  // namespace ethos::api_test
