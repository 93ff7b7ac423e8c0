// Loading a case base (JSON array of objects, or CSV with a header line) against a Schema, and
// fitting the encoders once. Every problem with the file is an Error naming `file:line` and the
// field: a missing file, an empty file, a wrong column count, a column the schema needs but the
// file lacks (or one the file has that the schema does not declare), a non-numeric value in a
// numeric feature, NaN/inf, a duplicate case id, a label other than 0/1, an empty intention.
#pragma once

#include <string>
#include <vector>

#include "engine/knowledge/schema.hpp"
#include "ethos/result.hpp"

namespace ethos::kb {

inline constexpr std::size_t max_cases = 1'000'000;
// The category of a null text cell of a categorical feature (see load_case_base). A query's none
// omits the feature, so a case's `None` stands for "no value", not a value a query gives.
inline constexpr const char* null_category = "None";

struct Case {
    std::int64_t id = 0;
    std::vector<Value> features;   // aligned with Schema::features
    int label = 0;                 // 0 or 1
    std::string intention;
    std::uint32_t line = 0;        // where it is in the file, for messages
};

struct CaseBase {
    Schema schema;
    std::string path;
    std::vector<Case> cases;           // file order
    std::vector<Encoder> encoders;     // aligned with Schema::features (raw but for Coding::transform)
    // Features coded by categories: the sorted distinct values of each, so a value's code is its index.
    std::vector<std::vector<Value>> categories;
    std::string digest;                // SHA-256 of the file's bytes, as read (Policy::digest)
};

// Text cells of categorical features keep JSON null as its own category `None` (as the
// reference's pandas does); null or an empty CSV cell in a numeric feature is missing.
// How each kind reads its cells is its entry's `read` (feature_kinds.hpp).
//
// Details: the format follows the extension (.json or .csv, any case). Categories are ordered
// numbers ascending, then text in byte order, then `None` last (sklearn's OrdinalEncoder puts
// None after the sorted values: SPEC §7.3 has med_name = med_a, med_b, med_c, None); a literal
// text "None" in a column that also has nulls is the same category. A categorical column is
// "text" when any of its values is a string (JSON) or does not parse as a finite number (CSV);
// otherwise its values are numbers and null is missing. An empty CSV cell is null, as is a quoted
// empty one. Blank CSV lines are skipped. Messages read `path:line: field 'name': what`, where the
// line is the JSON object's first line or the CSV record's; a file over 64 MiB, or with more than
// max_cases cases, is an Error too.
Result<CaseBase> load_case_base(const std::string& path, const Schema& schema);

}  // namespace ethos::kb
