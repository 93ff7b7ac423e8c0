// What the policy's `knowledge` block says about a case base, in engine terms. The checker
// builds a Schema (check::KnowledgeInfo); this module knows nothing of the language.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/knowledge/feature_kinds.hpp"
#include "engine/knowledge/selection.hpp"

namespace ethos::kb {

struct Feature {
    std::string name;                     // the case-file column
    Kind kind = Kind::numeric;
    Transform transform = Transform::raw;
    // The transform's parameters in its entry's order (yeo_johnson: lambda, mean, scale; minmax:
    // min, max), the rest unused. Absent: fitted on the cases.
    std::optional<std::array<double, 3>> pinned;
    // The texts a query can give a categorical feature, when the policy's type says (an enum's
    // labels, the behaviours' names, true and false): a case-file text outside it could never be
    // matched, and is refused with its position. Absent: any text (the query is a string).
    std::optional<std::vector<std::string>> domain;
};

struct Schema {
    std::vector<Feature> features;        // the order in which distance terms are summed
    std::string id_column = "case_id";
    std::string label_column;             // 0 / 1 acceptability
    std::string intention_column;         // the value the expert's opinion is about
    std::vector<std::string> intentions;  // the values an intention may name (the governor's); empty: any
    std::optional<std::size_t> partition; // index into features: only cases with the query's value
    std::size_t k = 3;                    // a query may give its own (Retriever::consult)
    Selection selection = Selection::nearest;   // which of the ranked cases are the neighbours
    bool accept_ties = true;              // equal votes give opinion 1
    // Read decimal literals of a JSON case file as pandas' read_json(precise_float=False) does,
    // I + F·10⁻ⁿ in doubles (SPEC §7.2, quirk Q4: −0.3 becomes −0.30000000000000004). Needed to
    // reproduce the reference's distances to the last bit; off, literals are read correctly.
    // CSV files are always read correctly.
    bool pandas_json_floats = false;
};

}  // namespace ethos::kb
