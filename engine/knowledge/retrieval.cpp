// Consulting the case base (SPEC §7.4–7.5). Both methods share the query encoding, the subset
// rule, the value-difference metric and the exact distance; they differ only in how the K
// nearest are found. The kd-tree finds candidates (the K nearest in its own L1 arithmetic plus
// everything within that distance and a margin), then the exact distances are recomputed in the
// reference's order and stable-sorted, so both give identical Opinions.
//
// Thread-safe: the kd-tree method builds subsets and trees on first use, in caches behind a
// shared mutex (entries are never removed, so a found entry stays valid without the lock).
// A query allocates nothing in steady state: its buffers are the caller's Scratch, the cache is
// found by a view of the key, and the VDM terms of a subset are computed when it is built.
#include "engine/knowledge/retrieval.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <tuple>
#include <unordered_map>

#include <fmt/format.h>
#include <nanoflann.hpp>

namespace ethos::kb {

namespace {

constexpr double missing_code = std::numeric_limits<double>::quiet_NaN();

// A feature with more codes keeps no table of its VDM terms (m² of them) in its subset: they are
// computed per query instead.
constexpr std::size_t max_cached_codes = 256;

// The points of one kd-tree, row-major, in the layout nanoflann's dataset adaptor wants.
struct PointCloud {
    std::size_t dims = 0;
    std::vector<double> points;

    std::size_t kdtree_get_point_count() const { return dims == 0 ? 0 : points.size() / dims; }
    double kdtree_get_pt(std::size_t index, std::size_t dim) const { return points[index * dims + dim]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;
    }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L1_Adaptor<double, PointCloud, double, std::size_t>,
                                                 PointCloud, -1, std::size_t>;

// nanoflann's findNeighbors, its per-dimension distances in `dists`, which the caller keeps: its own
// (nanoflann 1.4.3) are a vector made at every search, a query's only allocations. Exact search.
template <class ResultSet>
void find_neighbours(const Tree& tree, ResultSet& result, const double* point, std::vector<double>& dists) {
    if (tree.size(tree) == 0 || !tree.root_node) return;
    dists.assign(tree.dim, 0.0);
    const double distsq = tree.computeInitialDistances(tree, point, dists);
    tree.searchLevel(result, point, tree.root_node, distsq, dists, 1.0f);
}

struct TreeEntry {
    PointCloud cloud;
    std::unique_ptr<Tree> tree;   // null when a coordinate is not finite: scan instead
};

// A set of features, one bit each: a single word for up to 64 features.
using Bits = std::vector<std::uint64_t>;

std::size_t words_for(std::size_t features) { return (features + 63) / 64; }
bool test(const Bits& bits, std::size_t f) { return ((bits[f / 64] >> (f % 64)) & 1u) != 0; }
void set(Bits& bits, std::size_t f) { bits[f / 64] |= std::uint64_t{1} << (f % 64); }

// Class counts of each code of the categorical features in a subset, for the VDM.
struct Vdm {
    std::vector<int> classes;                                    // labels present, first-appearance order
    std::vector<std::vector<std::array<std::size_t, 2>>> counts;  // [feature][code] = {#label 0, #label 1}

    std::size_t total(std::size_t f, std::size_t code) const { return counts[f][code][0] + counts[f][code][1]; }
    double p(std::size_t f, std::size_t code, int c) const {
        return static_cast<double>(counts[f][code][static_cast<std::size_t>(c)]) / static_cast<double>(total(f, code));
    }
};

// The subset for one (partition value, set of carried features), and its trees (kd-tree only).
struct SubsetEntry {
    std::vector<std::size_t> subset;
    Vdm vdm;
    // The VDM terms of each value-difference feature the query carries: rows[f][a·m + b] is the
    // term from query code a to code b (m codes), and row m, for an unknown code, is all 0. Empty
    // for a feature with more than max_cached_codes codes.
    std::vector<std::vector<double>> rows;
    std::map<Bits, std::unique_ptr<TreeEntry>> trees;   // by active dimensions
};

// The cache's key, and a view of it (a query's own bits) that finds an entry without a copy.
struct SubsetKey {
    bool partitioned = false;
    std::uint64_t bits = 0;   // of the partition value
    Bits carried;
};

struct SubsetKeyView {
    bool partitioned = false;
    std::uint64_t bits = 0;
    std::span<const std::uint64_t> carried;
};

struct SubsetLess {
    using is_transparent = void;
    template <class A, class B>
    bool operator()(const A& a, const B& b) const {
        if (a.partitioned != b.partitioned) return a.partitioned < b.partitioned;
        if (a.bits != b.bits) return a.bits < b.bits;
        return std::lexicographical_compare(a.carried.begin(), a.carried.end(), b.carried.begin(), b.carried.end());
    }
};

// A query, encoded.
struct Query {
    Bits carried;                  // the features in the query
    std::vector<double> value;     // encoded (categorical: the code, −1 unknown)
    // Set-valued features: the ids of the elements some case has (sorted), and how many elements
    // the query has in all (the others are in no case's set).
    std::vector<std::vector<std::uint32_t>> sets;
    std::vector<std::size_t> set_size;

    bool has(std::size_t f) const { return test(carried, f); }
};

struct Ranked {
    std::size_t index;
    double distance;
};

// The reference's stable sort by distance (NaN, only from infinite encodings, last), made a
// total order by the case index: candidates come in KB order, so exact ties keep file order, and
// a partial sort (no buffer, unlike std::stable_sort) picks the same K in the same order.
bool before(const Ranked& a, const Ranked& b) {
    const auto less = [](double x, double y) { return x < y || (!std::isnan(x) && std::isnan(y)); };
    if (less(a.distance, b.distance)) return true;
    if (less(b.distance, a.distance)) return false;
    return a.index < b.index;
}

void set_number(Value& v, double x) {
    v.tag = Value::Tag::number;
    v.number = x;
}

// What one partition's cases hold (all the cases, for a query without the partition's value):
// what a query is compared with to tell unfamiliar ground (Unfamiliar).
struct Ground {
    std::size_t cases = 0;
    std::vector<double> low, high;                 // [feature]: numeric features' raw values; NaN when none
    std::vector<std::vector<double>> codes;        // [feature]: the codes held, ascending (categories, own)
    std::vector<std::vector<Value>> held;          // [feature]: their values, in the same order
    std::optional<double> far;                     // the largest nearest-other-case distance
};

}  // namespace

struct Retriever::Scratch::Buffers {
    Query q;
    std::vector<std::size_t> subset;           // brute force
    Vdm vdm;                                   // brute force
    std::vector<std::vector<double>> rows;     // [f]: terms computed for this query, when not cached
    std::vector<const double*> tables;         // [f]: the terms from the query's code to every code
    Bits active;
    std::vector<double> point, dists;
    std::vector<double> box;                   // a kd-tree search's distances per dimension
    std::vector<std::size_t> indices, positions, cases;
    std::vector<std::pair<std::size_t, double>> within;
    std::vector<Ranked> ranked;
    std::vector<double> ranked_distances;      // of the ranked cases a selection sees
    std::vector<const std::string*> intentions;
};

Retriever::Scratch::Scratch() = default;
Retriever::Scratch::~Scratch() = default;
Retriever::Scratch::Scratch(Scratch&&) noexcept = default;
Retriever::Scratch& Retriever::Scratch::operator=(Scratch&&) noexcept = default;

struct Retriever::Impl {
    using Buffers = Scratch::Buffers;

    const CaseBase* base = nullptr;
    Method method = Method::brute_force;
    std::size_t nf = 0, n = 0;
    std::vector<Metric> metric;   // of each feature, from its kind's entry (read in the hot loop)
    std::vector<double> enc;   // [feature * n + case]: encoded value or code; NaN when missing
    std::vector<std::unordered_map<std::string, std::size_t>> text_codes;
    std::vector<std::map<double, std::size_t>> number_codes;
    // Set-valued features: each element text's id, and each case's set as sorted ids ([f][case]).
    std::vector<std::unordered_map<std::string, std::uint32_t>> element_ids;
    std::vector<std::vector<std::vector<std::uint32_t>>> sets;
    bool any_jaccard = false;   // a feature the kd-tree has no coordinate for
    mutable std::shared_mutex cache_mutex;   // guards `cache` and every entry's `trees`
    mutable std::map<SubsetKey, std::unique_ptr<SubsetEntry>, SubsetLess> cache;
    // What each partition holds, by the bits of its code, and what all the cases hold; made once.
    std::map<std::uint64_t, Ground> grounds;
    Ground whole;

    Impl(const CaseBase& b, Method m) : base(&b), method(m), nf(b.schema.features.size()), n(b.cases.size()) {
        text_codes.resize(nf);
        number_codes.resize(nf);
        element_ids.resize(nf);
        sets.resize(nf);
        for (const Feature& feature : b.schema.features) metric.push_back(entry(feature.kind).metric);
        any_jaccard = std::find(metric.begin(), metric.end(), Metric::jaccard) != metric.end();
        for (std::size_t f = 0; f < nf; ++f) {
            if (f >= b.categories.size()) break;
            const auto& cats = b.categories[f];
            for (std::size_t code = 0; code < cats.size(); ++code) {
                if (cats[code].tag == Value::Tag::number) {
                    number_codes[f].emplace(cats[code].number, code);
                } else {
                    text_codes[f].emplace(cats[code].text, code);
                }
            }
        }
        enc.assign(nf * n, missing_code);
        for (std::size_t f = 0; f < nf; ++f) {
            const KindEntry& kind = entry(b.schema.features[f].kind);
            for (std::size_t i = 0; i < n; ++i) {
                const Value& v = b.cases[i].features[f];
                if (v.tag == Value::Tag::missing) continue;
                double& e = enc[f * n + i];
                switch (kind.coding) {
                case Coding::categories:
                    e = code_of(f, v);
                    break;
                case Coding::transform:
                    e = v.tag == Value::Tag::number ? b.encoders[f].encode(v.number) : missing_code;
                    break;
                case Coding::own:
                    e = kind.code(v).value_or(missing_code);
                    break;
                case Coding::none:
                    e = 0.0;
                    break;
                case Coding::set: {
                    if (v.tag != Value::Tag::set) {
                        e = missing_code;
                        break;
                    }
                    e = 0.0;
                    if (sets[f].empty()) sets[f].resize(n);
                    auto& ids = sets[f][i];
                    for (const std::string& item : v.items)
                        ids.push_back(element_ids[f].try_emplace(item, static_cast<std::uint32_t>(element_ids[f].size())).first->second);
                    std::sort(ids.begin(), ids.end());
                    break;
                }
                }
            }
        }
        build_grounds();
    }

    double at(std::size_t f, std::size_t i) const { return enc[f * n + i]; }

    bool is_partition(std::size_t f) const { return base->schema.partition && *base->schema.partition == f; }

    // The code of a categorical value: its index among the categories, −1 when it is not one.
    double code_of(std::size_t f, const Value& v) const {
        if (v.tag == Value::Tag::number) {
            const auto it = number_codes[f].find(v.number);
            return it == number_codes[f].end() ? -1.0 : static_cast<double>(it->second);
        }
        if (v.tag == Value::Tag::text) {
            const auto it = text_codes[f].find(v.text);
            return it == text_codes[f].end() ? -1.0 : static_cast<double>(it->second);
        }
        return -1.0;
    }

    std::size_t code_count(std::size_t f) const { return f < base->categories.size() ? base->categories[f].size() : 0; }

    // The query into `q`, and as reported into `encoded` (assigned in place, keeping capacity).
    void encode(const std::vector<Value>& query, Query& q, std::vector<Value>& encoded) const {
        q.carried.assign(words_for(nf), 0);
        q.value.assign(nf, 0.0);
        q.sets.resize(nf);
        q.set_size.assign(nf, 0);
        encoded.resize(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            Value& e = encoded[f];
            e.tag = Value::Tag::missing;
            e.text.clear();
            e.number = 0.0;
            e.items.clear();
            if (f >= query.size()) continue;
            const Value& v = query[f];
            if (v.tag == Value::Tag::missing) continue;
            const KindEntry& kind = entry(base->schema.features[f].kind);
            switch (kind.coding) {
            case Coding::categories:
                if (v.tag == Value::Tag::number && !std::isfinite(v.number)) continue;
                q.value[f] = code_of(f, v);
                set_number(e, q.value[f]);
                break;
            case Coding::transform:
                // Text or a non-finite number cannot be compared: the feature is left out.
                if (v.tag != Value::Tag::number || !std::isfinite(v.number)) continue;
                q.value[f] = base->encoders[f].encode(v.number);
                set_number(e, q.value[f]);
                break;
            case Coding::own: {
                const auto code = kind.code(v);
                if (!code) continue;   // as above: a value the kind cannot code is left out
                q.value[f] = *code;
                set_number(e, q.value[f]);
                break;
            }
            case Coding::none:
                e = v;
                break;
            case Coding::set: {
                if (v.tag != Value::Tag::set) continue;   // as above
                auto& ids = q.sets[f];
                ids.clear();
                for (const std::string& item : v.items)
                    if (const auto it = element_ids[f].find(item); it != element_ids[f].end()) ids.push_back(it->second);
                std::sort(ids.begin(), ids.end());
                q.set_size[f] = v.items.size();
                e = v;
                break;
            }
            }
            set(q.carried, f);
        }
    }

    // Cases with the query's partition value and a value for every carried feature, in KB order.
    void subset_of(const Query& q, std::vector<std::size_t>& subset) const {
        subset.clear();
        const auto& partition = base->schema.partition;
        for (std::size_t i = 0; i < n; ++i) {
            if (partition && q.has(*partition) && !(at(*partition, i) == q.value[*partition])) continue;
            bool ok = true;
            for (std::size_t f = 0; f < nf && ok; ++f) {
                if (q.has(f) && std::isnan(at(f, i))) ok = false;
            }
            if (ok) subset.push_back(i);
        }
    }

    // Why the subset is empty, in words: no case in the query's partition, or which feature the
    // partition's first case lacks. Only computed when it is empty.
    std::string why_no_case(const Query& q, const std::vector<Value>& raw) const {
        const auto& features = base->schema.features;
        const auto& partition = base->schema.partition;
        const bool partitioned = partition && q.has(*partition);
        std::string part;  // e.g. "action `lonely`"
        if (partitioned) {
            const Value& v = raw[*partition];
            part = fmt::format("{} `{}`", features[*partition].name, v.tag == Value::Tag::text ? v.text : fmt::format("{}", v.number));
        }
        std::size_t count = 0;
        std::optional<std::size_t> first;
        for (std::size_t i = 0; i < n; ++i) {
            if (partitioned && !(at(*partition, i) == q.value[*partition])) continue;
            if (!first) first = i;
            ++count;
        }
        if (count == 0) return fmt::format("no case has {}", part);
        std::size_t lacking = 0;
        for (std::size_t f = 0; f < nf; ++f)
            if (q.has(f) && std::isnan(at(f, *first))) {
                lacking = f;
                break;
            }
        const std::string with = part.empty() ? "" : " with " + part;
        if (count == 1)
            return fmt::format("the one case{} (case {}) has no `{}`, which the query carries", with, base->cases[*first].id,
                               features[lacking].name);
        return fmt::format("none of the {} cases{} has every feature the query carries (case {} has no `{}`)", count, with,
                           base->cases[*first].id, features[lacking].name);
    }

    bool vdm_feature(const Query& q, std::size_t f) const {
        return q.has(f) && metric[f] == Metric::value_difference && !is_partition(f);
    }

    // The class counts of `subset` into `vdm` (reused: a feature the query leaves out has none).
    void fit_vdm(const Query& q, const std::vector<std::size_t>& subset, Vdm& vdm) const {
        vdm.classes.clear();
        bool seen[2] = {false, false};
        for (const std::size_t i : subset) {
            const int label = base->cases[i].label;
            if (!seen[label]) {
                seen[label] = true;
                vdm.classes.push_back(label);
            }
        }
        vdm.counts.resize(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            auto& counts = vdm.counts[f];
            if (!vdm_feature(q, f)) {
                counts.clear();
                continue;
            }
            counts.assign(code_count(f), {0, 0});
            for (const std::size_t i : subset) {
                counts[static_cast<std::size_t>(at(f, i))][static_cast<std::size_t>(base->cases[i].label)] += 1;
            }
        }
    }

    // The VDM term from code `ca` to every code into row[0, m): Σ_c |p(a,c) − p(b,c)| over the
    // classes in first-appearance order; 0 when either code does not occur in the subset.
    void term_row(const Vdm& vdm, std::size_t f, std::size_t ca, double* row) const {
        const std::size_t m = code_count(f);
        std::fill(row, row + m, 0.0);
        if (vdm.total(f, ca) == 0) return;
        for (std::size_t cb = 0; cb < m; ++cb) {
            if (vdm.total(f, cb) == 0) continue;
            double t = 0.0;
            for (const int c : vdm.classes) t += std::abs(vdm.p(f, ca, c) - vdm.p(f, cb, c));
            row[cb] = t;
        }
    }

    // Every row of terms of the subset's value-difference features, once, when it is built.
    void fill_rows(const Query& q, SubsetEntry& s) const {
        s.rows.resize(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            const std::size_t m = code_count(f);
            if (!vdm_feature(q, f) || m > max_cached_codes) continue;
            s.rows[f].assign((m + 1) * m, 0.0);   // row m, an unknown code, stays 0
            for (std::size_t a = 0; a < m; ++a) term_row(s.vdm, f, a, s.rows[f].data() + a * m);
        }
    }

    // b.tables[f]: the terms from the query's code of each value-difference feature to every code,
    // in `cached` when there (kd-tree), else computed into b.rows.
    void pick_tables(const Query& q, const Vdm& vdm, const std::vector<std::vector<double>>* cached, Buffers& b) const {
        b.tables.assign(nf, nullptr);
        b.rows.resize(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            if (!vdm_feature(q, f)) continue;
            const std::size_t m = code_count(f);
            const double a = q.value[f];
            const std::size_t row = a < 0 ? m : static_cast<std::size_t>(a);
            if (cached && !(*cached)[f].empty()) {
                b.tables[f] = (*cached)[f].data() + row * m;
                continue;
            }
            auto& own = b.rows[f];
            own.assign(m, 0.0);
            if (row < m) term_row(vdm, f, row, own.data());
            b.tables[f] = own.data();
        }
    }

    // The distance from the query to case i, summed in schema feature order from 0.
    double distance(const Query& q, const double* const* tables, std::size_t i, std::vector<Term>* terms) const {
        double d = 0.0;
        for (std::size_t f = 0; f < nf; ++f) {
            if (!q.has(f) || is_partition(f)) continue;
            double t = 0.0;
            switch (metric[f]) {
            case Metric::none:
                continue;
            case Metric::value_difference:
                t = tables[f][static_cast<std::size_t>(at(f, i))];
                break;
            case Metric::absolute_difference:
                t = std::abs(at(f, i) - q.value[f]);
                break;
            case Metric::jaccard:
                t = jaccard(q, f, i);
                break;
            }
            d += t;
            if (terms) terms->push_back(Term{f, t});
        }
        return d;
    }

    // |A Δ B| / |A ∪ B| from the query's set to case i's, 0 when both are empty.
    double jaccard(const Query& q, std::size_t f, std::size_t i) const {
        const std::vector<std::uint32_t>& a = q.sets[f];
        const std::vector<std::uint32_t>& b = sets[f][i];
        std::size_t common = 0;
        for (std::size_t x = 0, y = 0; x < a.size() && y < b.size();) {
            if (a[x] < b[y]) {
                ++x;
            } else if (b[y] < a[x]) {
                ++y;
            } else {
                ++common, ++x, ++y;
            }
        }
        const std::size_t all = q.set_size[f] + b.size() - common;
        if (all == 0) return 0.0;
        return static_cast<double>(all - common) / static_cast<double>(all);
    }

    // Exact distances for `candidates` (in KB order), ranked in the reference's order (the first k,
    // or all when the selection needs all), then cut to the neighbours by the schema's selection.
    void nearest(const Query& q, const double* const* tables, const std::vector<std::size_t>& candidates, std::size_t k,
                 Buffers& b) const {
        std::vector<Ranked>& ranked = b.ranked;
        ranked.clear();
        for (const std::size_t i : candidates) ranked.push_back({i, distance(q, tables, i, nullptr)});
        const SelectionEntry& rule = entry(base->schema.selection);
        const std::size_t sorted = rule.needs_all ? ranked.size() : std::min(k, ranked.size());
        std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(sorted), ranked.end(), before);
        b.ranked_distances.clear();
        for (std::size_t j = 0; j < sorted; ++j) b.ranked_distances.push_back(ranked[j].distance);
        ranked.resize(std::min(sorted, rule.keep(b.ranked_distances, k)));
    }

    // kd-tree: the cached subset for this query's partition value and carried features. Found
    // without a copy of the key; built (outside the lock: it reads only the base) on first use.
    SubsetEntry& subset_entry(const Query& q) const {
        const auto& partition = base->schema.partition;
        const bool partitioned = partition && q.has(*partition);
        const std::uint64_t bits = partitioned ? std::bit_cast<std::uint64_t>(q.value[*partition]) : 0;
        {
            const std::shared_lock read(cache_mutex);
            if (auto it = cache.find(SubsetKeyView{partitioned, bits, q.carried}); it != cache.end()) return *it->second;
        }
        auto entry = std::make_unique<SubsetEntry>();
        subset_of(q, entry->subset);
        fit_vdm(q, entry->subset, entry->vdm);
        fill_rows(q, *entry);
        const std::unique_lock write(cache_mutex);
        // Another thread may have won.
        return *cache.try_emplace(SubsetKey{partitioned, bits, q.carried}, std::move(entry)).first->second;
    }

    // The coordinates of the tree: absolute-difference features as coded; a value-difference
    // feature with two classes as 2·p(v, 1) (then |2p(a,1) − 2p(b,1)| is its VDM term); one with
    // one class, or whose query code is absent from the subset, contributes 0 and is dropped.
    void active_dims(const Query& q, const Vdm& vdm, Bits& active) const {
        active.assign(words_for(nf), 0);
        for (std::size_t f = 0; f < nf; ++f) {
            if (!q.has(f) || is_partition(f)) continue;
            if (metric[f] == Metric::absolute_difference) set(active, f);
            if (metric[f] == Metric::value_difference && vdm.classes.size() == 2 && q.value[f] >= 0 &&
                vdm.total(f, static_cast<std::size_t>(q.value[f])) > 0) {
                set(active, f);
            }
        }
    }

    double coordinate(const Vdm& vdm, std::size_t f, double value) const {
        if (metric[f] == Metric::value_difference) return 2.0 * vdm.p(f, static_cast<std::size_t>(value), 1);
        return value;
    }

    TreeEntry& tree_entry(SubsetEntry& s, const Bits& active) const {
        {
            const std::shared_lock read(cache_mutex);
            if (auto it = s.trees.find(active); it != s.trees.end()) return *it->second;
        }
        auto entry = std::make_unique<TreeEntry>();
        std::size_t dims = 0;
        for (const std::uint64_t word : active) dims += static_cast<std::size_t>(std::popcount(word));
        entry->cloud.dims = dims;
        entry->cloud.points.reserve(dims * s.subset.size());
        bool finite = true;
        for (const std::size_t i : s.subset) {
            for (std::size_t f = 0; f < nf; ++f) {
                if (!test(active, f)) continue;
                const double x = coordinate(s.vdm, f, at(f, i));
                finite = finite && std::isfinite(x);
                entry->cloud.points.push_back(x);
            }
        }
        if (dims > 0 && finite && !s.subset.empty()) {
            entry->tree = std::make_unique<Tree>(static_cast<int>(dims), entry->cloud,
                                                 nanoflann::KDTreeSingleIndexAdaptorParams(10));
        }
        const std::unique_lock write(cache_mutex);
        return *s.trees.try_emplace(active, std::move(entry)).first->second;
    }

    // A query with a set-valued feature is scanned: the tree has no coordinate for its term.
    bool carries_jaccard(const Query& q) const {
        if (!any_jaccard) return false;
        for (std::size_t f = 0; f < nf; ++f)
            if (q.has(f) && metric[f] == Metric::jaccard && !is_partition(f)) return true;
        return false;
    }

    // kd-tree: the cases (in KB order) that may be among the K nearest: s.subset itself, or b.cases.
    const std::vector<std::size_t>& candidates(const Query& q, SubsetEntry& s, std::size_t k, Buffers& b) const {
        if (s.subset.size() <= k || carries_jaccard(q) || entry(base->schema.selection).needs_all) return s.subset;
        active_dims(q, s.vdm, b.active);
        TreeEntry& t = tree_entry(s, b.active);
        if (!t.tree) return s.subset;
        b.point.clear();
        for (std::size_t f = 0; f < nf; ++f) {
            if (!test(b.active, f)) continue;
            b.point.push_back(coordinate(s.vdm, f, q.value[f]));
            if (!std::isfinite(b.point.back())) return s.subset;
        }
        b.indices.assign(k, 0);
        b.dists.assign(k, 0.0);
        nanoflann::KNNResultSet<double, std::size_t> nearest(k);   // as knnSearch does
        nearest.init(b.indices.data(), b.dists.data());
        find_neighbours(*t.tree, nearest, b.point.data(), b.box);
        const std::size_t found = nearest.size();
        if (found < k) return s.subset;
        // The tree's L1 sums differ from the exact distance by rounding only (≤ dims·2⁻⁵² relative,
        // a few ulps absolute for the VDM coordinates): a margin of 1e-9 relative is ample, and
        // keeps every exact tie at the K-th distance among the candidates.
        const double kth = *std::max_element(b.dists.begin(), b.dists.begin() + static_cast<std::ptrdiff_t>(found));
        const double radius = kth + 1e-9 * (1.0 + kth);
        // As radiusSearch, unsorted: the result set clears `within`, keeping its capacity.
        nanoflann::RadiusResultSet<double, std::size_t> within(radius, b.within);
        find_neighbours(*t.tree, within, b.point.data(), b.box);
        b.positions.clear();
        for (const auto& hit : b.within) b.positions.push_back(hit.first);
        for (std::size_t j = 0; j < found; ++j) b.positions.push_back(b.indices[j]);
        std::sort(b.positions.begin(), b.positions.end());
        b.positions.erase(std::unique(b.positions.begin(), b.positions.end()), b.positions.end());
        b.cases.clear();
        for (const std::size_t pos : b.positions) b.cases.push_back(s.subset[pos]);
        return b.cases;
    }

    // Builds, ahead of any query, the subset and the tree a query carrying every feature uses in
    // each partition (the governor's usual query), so that no decision pays for them.
    void prepare() const {
        if (method != Method::kd_tree) return;
        const auto& partition = base->schema.partition;
        const std::size_t partitions = partition ? code_count(*partition) : 1;
        for (std::size_t c = 0; c < partitions; ++c) {
            Query q;
            q.carried.assign(words_for(nf), 0);
            for (std::size_t f = 0; f < nf; ++f) set(q.carried, f);   // as encode() sets them: no bit past nf
            q.value.assign(nf, 0.0);
            if (partition) q.value[*partition] = static_cast<double>(c);
            SubsetEntry& s = subset_entry(q);
            for (std::size_t f = 0; f < nf; ++f) {   // a code the subset has, so the feature is active
                if (metric[f] != Metric::value_difference || is_partition(f) || s.vdm.counts.size() <= f) continue;
                for (std::size_t code = 0; code < s.vdm.counts[f].size(); ++code)
                    if (s.vdm.total(f, code) > 0) {
                        q.value[f] = static_cast<double>(code);
                        break;
                    }
            }
            if (s.subset.size() > base->schema.k && !carries_jaccard(q) && !entry(base->schema.selection).needs_all) {
                Bits active;
                active_dims(q, s.vdm, active);
                (void)tree_entry(s, active);
            }
        }
    }

    // The partition's cases into `g` (ranges, values held), then its far-case threshold.
    void fill_ground(Ground& g, const std::vector<std::size_t>& members, bool across) const {
        g.cases = members.size();
        g.low.assign(nf, missing_code);
        g.high.assign(nf, missing_code);
        g.codes.assign(nf, {});
        g.held.assign(nf, {});
        for (std::size_t f = 0; f < nf; ++f) {
            const Coding coding = entry(base->schema.features[f].kind).coding;
            if (coding == Coding::none || coding == Coding::set || is_partition(f)) continue;
            for (const std::size_t i : members) {
                const double e = at(f, i);
                if (std::isnan(e)) continue;
                if (coding == Coding::transform) {
                    const double x = base->cases[i].features[f].number;
                    if (std::isnan(g.low[f]) || x < g.low[f]) g.low[f] = x;
                    if (std::isnan(g.high[f]) || x > g.high[f]) g.high[f] = x;
                    continue;
                }
                auto& codes = g.codes[f];
                const auto at_code = std::lower_bound(codes.begin(), codes.end(), e);
                if (at_code != codes.end() && *at_code == e) continue;
                g.held[f].insert(g.held[f].begin() + (at_code - codes.begin()), base->cases[i].features[f]);
                codes.insert(at_code, e);
            }
        }
        g.far = far_of(members, across);
    }

    // The largest distance of a member to its nearest other member, each measured as a query
    // carrying the member's own features is (its subset of the members, its value-difference
    // tables); none with fewer than two members or more than max_far_partition.
    std::optional<double> far_of(const std::vector<std::size_t>& members, bool across) const {
        if (members.size() < 2 || members.size() > max_far_partition) return std::nullopt;
        Buffers b;
        std::vector<Value> raw, encoded;
        std::optional<double> far;
        for (const std::size_t i : members) {
            raw = base->cases[i].features;
            encode(raw, b.q, encoded);
            // Measured across partitions, as a query without the partition's value is.
            if (across && base->schema.partition) {
                const std::size_t f = *base->schema.partition;
                b.q.carried[f / 64] &= ~(std::uint64_t{1} << (f % 64));
            }
            // As subset_of, among the members only (which share the partition value, or are all).
            b.subset.clear();
            for (const std::size_t j : members) {
                bool ok = true;
                for (std::size_t f = 0; f < nf && ok; ++f) ok = !(b.q.has(f) && std::isnan(at(f, j)));
                if (ok) b.subset.push_back(j);
            }
            fit_vdm(b.q, b.subset, b.vdm);
            pick_tables(b.q, b.vdm, nullptr, b);
            std::optional<double> nearest;
            for (const std::size_t j : b.subset) {
                if (j == i) continue;
                const double d = distance(b.q, b.tables.data(), j, nullptr);
                if (!std::isnan(d) && (!nearest || d < *nearest)) nearest = d;
            }
            if (nearest && (!far || *nearest > *far)) far = nearest;
        }
        return far;
    }

    void build_grounds() {
        std::vector<std::size_t> all(n);
        for (std::size_t i = 0; i < n; ++i) all[i] = i;
        const auto& partition = base->schema.partition;
        if (partition) {
            std::map<std::uint64_t, std::vector<std::size_t>> members;
            for (std::size_t i = 0; i < n; ++i) {
                const double e = at(*partition, i);
                if (!std::isnan(e)) members[std::bit_cast<std::uint64_t>(e)].push_back(i);
            }
            for (const auto& [bits, cases] : members) fill_ground(grounds[bits], cases, false);
        }
        fill_ground(whole, all, true);
    }

    const Ground* ground_of(const Query& q) const {
        const auto& partition = base->schema.partition;
        if (!(partition && q.has(*partition))) return &whole;
        const auto it = grounds.find(std::bit_cast<std::uint64_t>(q.value[*partition]));
        return it == grounds.end() ? nullptr : &it->second;
    }

    // The flags of a query (Unfamiliar) into out.unfamiliar, assigned in place; after the
    // neighbours are found, for a far case.
    void assess(const Query& q, const std::vector<Value>& query, Opinion& out) const {
        std::size_t count = 0;
        const auto next = [&]() -> Unfamiliar& {
            if (out.unfamiliar.size() <= count) out.unfamiliar.resize(count + 1);
            Unfamiliar& u = out.unfamiliar[count++];
            u.held = nullptr;
            u.low = u.high = u.distance = u.threshold = 0.0;
            u.case_id = 0;
            u.feature = 0;
            return u;
        };
        const Ground* g = ground_of(q);
        out.partition_size = g ? g->cases : 0;
        if (g != nullptr && g->cases > 0) {
            for (std::size_t f = 0; f < nf; ++f) {
                if (!q.has(f) || is_partition(f)) continue;
                const Coding coding = entry(base->schema.features[f].kind).coding;
                bool outside = false, unseen = false;
                if (coding == Coding::transform) {
                    const double x = query[f].number;
                    outside = !std::isnan(g->low[f]) && (x < g->low[f] || x > g->high[f]);
                } else if (coding == Coding::categories || coding == Coding::own) {
                    const auto& codes = g->codes[f];
                    unseen = !codes.empty() && !std::binary_search(codes.begin(), codes.end(), q.value[f]);
                }
                if (!outside && !unseen) continue;
                Unfamiliar& u = next();
                u.kind = outside ? Unfamiliar::Kind::outside_range : Unfamiliar::Kind::unseen_value;
                u.feature = f;
                u.value = query[f];
                if (outside) {
                    u.low = g->low[f];
                    u.high = g->high[f];
                } else {
                    u.held = &g->held[f];
                }
            }
            if (g->far && !out.neighbours.empty() && out.neighbours.front().distance > *g->far) {
                Unfamiliar& u = next();
                u.kind = Unfamiliar::Kind::far_case;
                u.case_id = out.neighbours.front().case_id;
                u.distance = out.neighbours.front().distance;
                u.threshold = *g->far;
            }
        }
        out.unfamiliar.resize(count);
    }

    // The K nearest into out.neighbours (assigned in place), their votes into out.votes.
    void fill_neighbours(const Query& q, const std::function<double(double)>& weight, const Buffers& b,
                         Opinion& out) const {
        out.neighbours.resize(b.ranked.size());
        for (std::size_t j = 0; j < b.ranked.size(); ++j) {
            const Ranked& r = b.ranked[j];
            const Case& c = base->cases[r.index];
            Neighbour& nb = out.neighbours[j];
            nb.index = r.index;
            nb.case_id = c.id;
            nb.terms.clear();
            nb.terms.reserve(nf);   // a new neighbour: one allocation, not one per doubling
            nb.distance = distance(q, b.tables.data(), r.index, &nb.terms);
            nb.weight = weight(nb.distance);
            nb.label = c.label;
            nb.intention = c.intention;
            out.votes[c.label] += nb.weight;
        }
    }

    // The opinion, and the distinct intentions of the neighbours that agree with it, sorted.
    void decide(Opinion& out, Buffers& b) const {
        if (base->schema.accept_ties) {
            out.opinion = out.votes[1] == std::max(out.votes[0], out.votes[1]) ? 1 : 0;
        } else {
            out.opinion = out.votes[1] > out.votes[0] ? 1 : 0;
        }
        b.intentions.clear();
        for (const Neighbour& nb : out.neighbours)
            if (nb.label == out.opinion) b.intentions.push_back(&nb.intention);
        std::sort(b.intentions.begin(), b.intentions.end(), [](const std::string* x, const std::string* y) { return *x < *y; });
        const auto last = std::unique(b.intentions.begin(), b.intentions.end(),
                                      [](const std::string* x, const std::string* y) { return *x == *y; });
        out.intention.resize(static_cast<std::size_t>(last - b.intentions.begin()));
        for (std::size_t j = 0; j < out.intention.size(); ++j) out.intention[j] = *b.intentions[j];
    }

    void consult(const std::vector<Value>& query, const std::function<double(double)>& weight, std::size_t k, Opinion& out,
                 Buffers& b) const {
        encode(query, b.q, out.encoded_query);
        const Query& q = b.q;
        out.votes[0] = out.votes[1] = 0.0;
        out.no_case.clear();

        const std::vector<std::size_t>* subset = &b.subset;
        const Vdm* vdm = &b.vdm;
        SubsetEntry* entry = nullptr;
        if (method == Method::kd_tree) {
            entry = &subset_entry(q);
            subset = &entry->subset;
            vdm = &entry->vdm;
        } else {
            subset_of(q, b.subset);
            fit_vdm(q, b.subset, b.vdm);
        }
        out.subset_size = subset->size();
        if (subset->empty()) {
            out.opinion = -1;
            out.neighbours.clear();
            out.intention.clear();
            out.no_case = why_no_case(q, query);
            assess(q, query, out);
            return;
        }
        pick_tables(q, *vdm, entry ? &entry->rows : nullptr, b);
        nearest(q, b.tables.data(), entry ? candidates(q, *entry, k, b) : *subset, k, b);
        fill_neighbours(q, weight, b, out);
        decide(out, b);
        assess(q, query, out);
    }
};

Retriever::Retriever(const CaseBase& base, Method method) : impl_(std::make_unique<Impl>(base, method)) {}
Retriever::~Retriever() = default;
Retriever::Retriever(Retriever&&) noexcept = default;
Retriever& Retriever::operator=(Retriever&&) noexcept = default;

void Retriever::prepare() const { impl_->prepare(); }

std::optional<double> Retriever::far_threshold(std::optional<double> partition) const {
    if (!partition) return impl_->whole.far;
    const auto it = impl_->grounds.find(std::bit_cast<std::uint64_t>(*partition));
    return it == impl_->grounds.end() ? std::nullopt : it->second.far;
}

Opinion Retriever::consult(const std::vector<Value>& query, const std::function<double(double)>& weight,
                           std::optional<std::size_t> k) const {
    Opinion op;
    Scratch scratch;
    consult(query, weight, op, scratch, k);
    return op;
}

void Retriever::consult(const std::vector<Value>& query, const std::function<double(double)>& weight, Opinion& out,
                        Scratch& scratch, std::optional<std::size_t> k) const {
    if (!scratch.buffers) scratch.buffers = std::make_unique<Scratch::Buffers>();
    impl_->consult(query, weight, k.value_or(impl_->base->schema.k), out, *scratch.buffers);
}

}  // namespace ethos::kb
