// Fuzz target: loading a case file against the facility policy's schema (its `knowledge`
// block). An input whose first non-blank byte is `[` or `{` is loaded as a .json file (both
// with the schema's own float reading and with pandas' one), anything else as .csv. A case base
// that loads is then consulted with each of its first cases as the query, by brute force and by
// kd-tree, and the two must give the same opinion, neighbours and votes (retrieval.hpp promises
// identical Opinions): a difference is a finding.
#include <cmath>
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "api/access.hpp"
#include "common.hpp"
#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/retrieval.hpp"

namespace {

using namespace ethos;

// The schema of the facility policy's `knowledge` block, from the policy loaded once.
const kb::Schema& facility_schema() {
    static const kb::Schema schema = [] {
        const Policy policy = fuzz::load_policy(fuzz::source_dir() / "policies" / "facility.policy");
        return detail::Access::data(policy)->program().knowledge.schema;
    }();
    return schema;
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// fmt, not `"literal" + std::string`: g++ 12 at -O3 warns falsely (-Wrestrict) on the latter.
std::string describe(const kb::Opinion& o) {
    std::string s = fmt::format("opinion {}, subset {}, votes {}/{}, neighbours", o.opinion, o.subset_size, o.votes[0], o.votes[1]);
    for (const kb::Neighbour& n : o.neighbours) s += fmt::format(" {}@{}", n.case_id, std::to_string(n.distance));
    return s;
}

void consult_both_ways(const kb::CaseBase& base) {
    const kb::Retriever brute(base, kb::Method::brute_force);
    const kb::Retriever tree(base, kb::Method::kd_tree);
    const auto weight = [](double d) { return d < 0.1 ? 10.0 : 1.0 / d; };
    std::vector<std::vector<kb::Value>> queries;
    for (std::size_t i = 0; i < base.cases.size() && i < 4; ++i) queries.push_back(base.cases[i].features);
    queries.emplace_back(base.schema.features.size(), kb::Value::missing());
    for (const auto& query : queries) {
        const kb::Opinion a = brute.consult(query, weight);
        const kb::Opinion b = tree.consult(query, weight);
        bool equal = a.opinion == b.opinion && a.subset_size == b.subset_size && same(a.votes[0], b.votes[0]) &&
                     same(a.votes[1], b.votes[1]) && a.intention == b.intention && a.neighbours.size() == b.neighbours.size();
        for (std::size_t k = 0; equal && k < a.neighbours.size(); ++k)
            equal = a.neighbours[k].index == b.neighbours[k].index && same(a.neighbours[k].distance, b.neighbours[k].distance);
        if (!equal) fuzz::finding("brute force and kd-tree retrieval disagree", "brute force: " + describe(a) + "\nkd-tree:     " + describe(b));
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const kb::Schema& schema = facility_schema();
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    const bool json = first != std::string_view::npos && (text[first] == '[' || text[first] == '{');
    const fuzz::fs::path path = fuzz::scratch_dir("cases") / (json ? "cases.json" : "cases.csv");
    fuzz::write_bytes(path, text);
    for (const bool pandas : {false, true}) {
        if (pandas && !json) break;
        kb::Schema s = schema;
        s.pandas_json_floats = pandas;
        auto base = kb::load_case_base(path.string(), s);
        if (!base) {
            if (base.error().message.empty()) fuzz::finding("a case file was rejected without a message");
            continue;
        }
        consult_both_ways(base.value());
    }
    return 0;
}
