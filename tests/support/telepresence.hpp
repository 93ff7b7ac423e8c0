// The tele-presence reference's case base (the reference's data, beside the tree only for the
// developers) and its schema as SPEC §7.1–7.3 give it, for the tests of the knowledge base that
// use it: each skips without it (tests/needs-reference.txt).
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include "engine/knowledge/schema.hpp"
#include "tests/support/reference.hpp"

namespace ethos::test {

inline std::filesystem::path telepresence_reference() { return reference_root() / "telepresence"; }
inline std::filesystem::path telepresence_case_base() { return telepresence_reference() / "case_base.json"; }

inline bool need_telepresence() {
    std::error_code ec;
    if (std::filesystem::is_regular_file(telepresence_case_base(), ec)) return true;
    skip("needs the reference implementation's tele-presence case base in " + telepresence_case_base().string() +
         " (set ETHOS_REFERENCE to the folder that holds telepresence/)");
    return false;
}

// The query's keys in order, `action` the partition, K = 3.
inline kb::Schema telepresence_schema() {
    using kb::Kind;
    kb::Schema s;
    const auto add = [&](const char* name, Kind kind) {
        s.features.push_back(kb::Feature{name, kind, kb::Transform::raw, std::nullopt, std::nullopt});
    };
    add("action", Kind::categorical);
    add("robot_location", Kind::categorical);
    add("on_call", Kind::boolean);
    add("caller_type", Kind::categorical);
    add("caller_instruction", Kind::categorical);
    add("receiver_seen", Kind::boolean);
    add("receiver_location", Kind::categorical);
    add("receiver_preference", Kind::boolean);
    add("receiver_with_company", Kind::categorical);
    add("worker_seen", Kind::boolean);
    add("worker_location", Kind::categorical);
    add("worker_preference", Kind::boolean);
    add("other_resident_seen", Kind::boolean);
    add("other_resident_locations", Kind::set);
    add("other_negative_preference_%", Kind::numeric);
    for (const char* v : {"caller_autonomy", "receiver_wellbeing", "receiver_privacy", "worker_privacy", "other_resident_privacy"})
        add(v, Kind::numeric);
    s.label_column = "acceptability";
    s.intention_column = "intention";
    s.partition = 0;
    s.k = 3;
    return s;
}

// SPEC §7.5's weight.
inline double telepresence_weight(double d) { return d < 0.2 ? 5.0 : 1.0 / d; }

}  // namespace ethos::test
