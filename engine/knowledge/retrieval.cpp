// Consulting the case base (SPEC §7.4–7.5). Both methods share the query encoding, the subset
// rule, the value-difference metric and the exact distance; they differ only in how the K
// nearest are found. The kd-tree finds candidates (the K nearest in its own L1 arithmetic plus
// everything within that distance and a margin), then the exact distances are recomputed in the
// reference's order and stable-sorted, so both give identical Opinions.
//
// Thread-safe: the kd-tree method builds subsets and trees on first use, in caches behind a
// shared mutex (entries are never removed, so a found entry stays valid without the lock).
#include "engine/knowledge/retrieval.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <tuple>
#include <unordered_map>

#include <fmt/format.h>
#include <nanoflann.hpp>

namespace ethos::kb {

namespace {

constexpr double missing_code = std::numeric_limits<double>::quiet_NaN();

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

struct TreeEntry {
    PointCloud cloud;
    std::unique_ptr<Tree> tree;   // null when a coordinate is not finite: scan instead
};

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
    std::map<std::vector<bool>, std::unique_ptr<TreeEntry>> trees;   // by active dimensions
};

using SubsetKey = std::tuple<bool, std::uint64_t, std::vector<bool>>;

// A query, encoded.
struct Query {
    std::vector<bool> carried;     // the feature is in the query
    std::vector<double> value;     // encoded (categorical: the code, −1 unknown)
    std::vector<Value> encoded;    // as reported in the Opinion
};

}  // namespace

struct Retriever::Impl {
    const CaseBase* base = nullptr;
    Method method = Method::brute_force;
    std::size_t nf = 0, n = 0;
    std::vector<Metric> metric;   // of each feature, from its kind's entry (read in the hot loop)
    std::vector<double> enc;   // [feature * n + case]: encoded value or code; NaN when missing
    std::vector<std::unordered_map<std::string, std::size_t>> text_codes;
    std::vector<std::map<double, std::size_t>> number_codes;
    mutable std::shared_mutex cache_mutex;   // guards `cache` and every entry's `trees`
    mutable std::map<SubsetKey, std::unique_ptr<SubsetEntry>> cache;

    Impl(const CaseBase& b, Method m) : base(&b), method(m), nf(b.schema.features.size()), n(b.cases.size()) {
        text_codes.resize(nf);
        number_codes.resize(nf);
        for (const Feature& feature : b.schema.features) metric.push_back(entry(feature.kind).metric);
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
                }
            }
        }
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

    Query encode(const std::vector<Value>& query) const {
        Query q;
        q.carried.assign(nf, false);
        q.value.assign(nf, 0.0);
        q.encoded.assign(nf, Value::missing());
        for (std::size_t f = 0; f < nf && f < query.size(); ++f) {
            const Value& v = query[f];
            if (v.tag == Value::Tag::missing) continue;
            const KindEntry& kind = entry(base->schema.features[f].kind);
            switch (kind.coding) {
            case Coding::categories:
                if (v.tag == Value::Tag::number && !std::isfinite(v.number)) continue;
                q.value[f] = code_of(f, v);
                q.encoded[f] = Value::of(q.value[f]);
                break;
            case Coding::transform:
                // Text or a non-finite number cannot be compared: the feature is left out.
                if (v.tag != Value::Tag::number || !std::isfinite(v.number)) continue;
                q.value[f] = base->encoders[f].encode(v.number);
                q.encoded[f] = Value::of(q.value[f]);
                break;
            case Coding::own: {
                const auto code = kind.code(v);
                if (!code) continue;   // as above: a value the kind cannot code is left out
                q.value[f] = *code;
                q.encoded[f] = Value::of(q.value[f]);
                break;
            }
            case Coding::none:
                q.encoded[f] = v;
                break;
            }
            q.carried[f] = true;
        }
        return q;
    }

    // Cases with the query's partition value and a value for every carried feature, in KB order.
    std::vector<std::size_t> subset_of(const Query& q) const {
        std::vector<std::size_t> subset;
        const auto& partition = base->schema.partition;
        for (std::size_t i = 0; i < n; ++i) {
            if (partition && q.carried[*partition] && !(at(*partition, i) == q.value[*partition])) continue;
            bool ok = true;
            for (std::size_t f = 0; f < nf && ok; ++f) {
                if (q.carried[f] && std::isnan(at(f, i))) ok = false;
            }
            if (ok) subset.push_back(i);
        }
        return subset;
    }

    // Why subset_of(q) is empty, in words: no case in the query's partition, or which feature the
    // partition's first case lacks. Only computed when it is empty.
    std::string why_no_case(const Query& q, const std::vector<Value>& raw) const {
        const auto& features = base->schema.features;
        const auto& partition = base->schema.partition;
        const bool partitioned = partition && q.carried[*partition];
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
            if (q.carried[f] && std::isnan(at(f, *first))) {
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
        return q.carried[f] && metric[f] == Metric::value_difference && !is_partition(f);
    }

    Vdm fit_vdm(const Query& q, const std::vector<std::size_t>& subset) const {
        Vdm vdm;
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
            if (!vdm_feature(q, f)) continue;
            auto& counts = vdm.counts[f];
            counts.assign(code_count(f), {0, 0});
            for (const std::size_t i : subset) {
                counts[static_cast<std::size_t>(at(f, i))][static_cast<std::size_t>(base->cases[i].label)] += 1;
            }
        }
        return vdm;
    }

    // The VDM term from the query's code to every code: Σ_c |p(a,c) − p(b,c)| over the classes in
    // first-appearance order; 0 when either code does not occur in the subset (or a is unknown).
    std::vector<std::vector<double>> term_tables(const Query& q, const Vdm& vdm) const {
        std::vector<std::vector<double>> tables(nf);
        for (std::size_t f = 0; f < nf; ++f) {
            if (!vdm_feature(q, f)) continue;
            auto& table = tables[f];
            table.assign(code_count(f), 0.0);
            const double a = q.value[f];
            if (a < 0) continue;
            const auto ca = static_cast<std::size_t>(a);
            if (vdm.total(f, ca) == 0) continue;
            for (std::size_t cb = 0; cb < table.size(); ++cb) {
                if (vdm.total(f, cb) == 0) continue;
                double t = 0.0;
                for (const int c : vdm.classes) t += std::abs(vdm.p(f, ca, c) - vdm.p(f, cb, c));
                table[cb] = t;
            }
        }
        return tables;
    }

    // The distance from the query to case i, summed in schema feature order from 0.
    double distance(const Query& q, const std::vector<std::vector<double>>& tables, std::size_t i,
                    std::vector<Term>* terms) const {
        double d = 0.0;
        for (std::size_t f = 0; f < nf; ++f) {
            if (!q.carried[f] || is_partition(f)) continue;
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
            }
            d += t;
            if (terms) terms->push_back(Term{f, t});
        }
        return d;
    }

    struct Ranked {
        std::size_t index;
        double distance;
    };

    // Exact distances for `candidates` (in KB order), stable-sorted, the first K.
    std::vector<Ranked> nearest(const Query& q, const std::vector<std::vector<double>>& tables,
                                const std::vector<std::size_t>& candidates) const {
        std::vector<Ranked> ranked;
        ranked.reserve(candidates.size());
        for (const std::size_t i : candidates) ranked.push_back({i, distance(q, tables, i, nullptr)});
        // NaN (only from infinite encodings) sorts last, so the order stays a strict weak order.
        std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
            return a.distance < b.distance || (!std::isnan(a.distance) && std::isnan(b.distance));
        });
        if (ranked.size() > base->schema.k) ranked.resize(base->schema.k);
        return ranked;
    }

    // kd-tree: the cached subset for this query's partition value and carried features.
    SubsetEntry& subset_entry(const Query& q) const {
        const auto& partition = base->schema.partition;
        const bool partitioned = partition && q.carried[*partition];
        const std::uint64_t bits = partitioned ? std::bit_cast<std::uint64_t>(q.value[*partition]) : 0;
        SubsetKey key{partitioned, bits, q.carried};
        {
            const std::shared_lock read(cache_mutex);
            if (auto it = cache.find(key); it != cache.end()) return *it->second;
        }
        auto entry = std::make_unique<SubsetEntry>();   // built outside the lock: it reads only the base
        entry->subset = subset_of(q);
        entry->vdm = fit_vdm(q, entry->subset);
        const std::unique_lock write(cache_mutex);
        return *cache.try_emplace(std::move(key), std::move(entry)).first->second;   // another thread may have won
    }

    // The coordinates of the tree: absolute-difference features as coded; a value-difference
    // feature with two classes as 2·p(v, 1) (then |2p(a,1) − 2p(b,1)| is its VDM term); one with
    // one class, or whose query code is absent from the subset, contributes 0 and is dropped.
    std::vector<bool> active_dims(const Query& q, const Vdm& vdm) const {
        std::vector<bool> active(nf, false);
        for (std::size_t f = 0; f < nf; ++f) {
            if (!q.carried[f] || is_partition(f)) continue;
            if (metric[f] == Metric::absolute_difference) active[f] = true;
            if (metric[f] == Metric::value_difference && vdm.classes.size() == 2 && q.value[f] >= 0 &&
                vdm.total(f, static_cast<std::size_t>(q.value[f])) > 0) {
                active[f] = true;
            }
        }
        return active;
    }

    double coordinate(const Vdm& vdm, std::size_t f, double value) const {
        if (metric[f] == Metric::value_difference) return 2.0 * vdm.p(f, static_cast<std::size_t>(value), 1);
        return value;
    }

    TreeEntry& tree_entry(SubsetEntry& s, const std::vector<bool>& active) const {
        {
            const std::shared_lock read(cache_mutex);
            if (auto it = s.trees.find(active); it != s.trees.end()) return *it->second;
        }
        auto entry = std::make_unique<TreeEntry>();
        const auto dims = static_cast<std::size_t>(std::count(active.begin(), active.end(), true));
        entry->cloud.dims = dims;
        entry->cloud.points.reserve(dims * s.subset.size());
        bool finite = true;
        for (const std::size_t i : s.subset) {
            for (std::size_t f = 0; f < nf; ++f) {
                if (!active[f]) continue;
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

    // kd-tree: the positions (into s.subset) that may be among the K nearest.
    std::vector<std::size_t> candidates(const Query& q, SubsetEntry& s) const {
        const std::size_t k = base->schema.k;
        const auto all = [&] {
            std::vector<std::size_t> every(s.subset.size());
            std::iota(every.begin(), every.end(), std::size_t{0});
            return every;
        };
        if (s.subset.size() <= k) return all();
        const auto active = active_dims(q, s.vdm);
        TreeEntry& t = tree_entry(s, active);
        if (!t.tree) return all();
        std::vector<double> point;
        for (std::size_t f = 0; f < nf; ++f) {
            if (!active[f]) continue;
            point.push_back(coordinate(s.vdm, f, q.value[f]));
            if (!std::isfinite(point.back())) return all();
        }
        std::vector<std::size_t> indices(k);
        std::vector<double> dists(k);
        const std::size_t found = t.tree->knnSearch(point.data(), k, indices.data(), dists.data());
        if (found < k) return all();
        // The tree's L1 sums differ from the exact distance by rounding only (≤ dims·2⁻⁵² relative,
        // a few ulps absolute for the VDM coordinates): a margin of 1e-9 relative is ample, and
        // keeps every exact tie at the K-th distance among the candidates.
        const double kth = *std::max_element(dists.begin(), dists.begin() + static_cast<std::ptrdiff_t>(found));
        const double radius = kth + 1e-9 * (1.0 + kth);
        std::vector<std::pair<std::size_t, double>> within;
        t.tree->radiusSearch(point.data(), radius, within, nanoflann::SearchParams(32, 0.0f, false));
        std::vector<std::size_t> positions;
        positions.reserve(within.size() + found);
        for (const auto& [pos, d] : within) positions.push_back(pos);
        for (std::size_t j = 0; j < found; ++j) positions.push_back(indices[j]);
        std::sort(positions.begin(), positions.end());
        positions.erase(std::unique(positions.begin(), positions.end()), positions.end());
        return positions;
    }

    // Builds, ahead of any query, the subset and the tree a query carrying every feature uses in
    // each partition (the governor's usual query), so that no decision pays for them.
    void prepare() const {
        if (method != Method::kd_tree) return;
        const auto& partition = base->schema.partition;
        const std::size_t partitions = partition ? code_count(*partition) : 1;
        for (std::size_t c = 0; c < partitions; ++c) {
            Query q;
            q.carried.assign(nf, true);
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
            if (s.subset.size() > base->schema.k) (void)tree_entry(s, active_dims(q, s.vdm));
        }
    }

    Opinion consult(const std::vector<Value>& query, const std::function<double(double)>& weight) const {
        const Query q = encode(query);
        Opinion op;
        op.encoded_query = q.encoded;

        std::vector<std::size_t> local_subset;
        Vdm local_vdm;
        const std::vector<std::size_t>* subset = &local_subset;
        const Vdm* vdm = &local_vdm;
        SubsetEntry* entry = nullptr;
        if (method == Method::kd_tree) {
            entry = &subset_entry(q);
            subset = &entry->subset;
            vdm = &entry->vdm;
        } else {
            local_subset = subset_of(q);
            local_vdm = fit_vdm(q, local_subset);
        }
        op.subset_size = subset->size();
        if (subset->empty()) {
            op.opinion = -1;
            op.no_case = why_no_case(q, query);
            return op;
        }
        const auto tables = term_tables(q, *vdm);
        std::vector<Ranked> ranked;
        if (entry) {
            std::vector<std::size_t> cases;
            for (const std::size_t pos : candidates(q, *entry)) cases.push_back(entry->subset[pos]);
            ranked = nearest(q, tables, cases);
        } else {
            ranked = nearest(q, tables, *subset);
        }

        for (const Ranked& r : ranked) {
            const Case& c = base->cases[r.index];
            Neighbour nb;
            nb.index = r.index;
            nb.case_id = c.id;
            nb.distance = distance(q, tables, r.index, &nb.terms);
            nb.weight = weight(nb.distance);
            nb.label = c.label;
            nb.intention = c.intention;
            op.votes[c.label] += nb.weight;
            op.neighbours.push_back(std::move(nb));
        }
        if (base->schema.accept_ties) {
            op.opinion = op.votes[1] == std::max(op.votes[0], op.votes[1]) ? 1 : 0;
        } else {
            op.opinion = op.votes[1] > op.votes[0] ? 1 : 0;
        }
        std::set<std::string> intentions;
        for (const Neighbour& nb : op.neighbours) {
            if (nb.label == op.opinion) intentions.insert(nb.intention);
        }
        op.intention.assign(intentions.begin(), intentions.end());
        return op;
    }
};

Retriever::Retriever(const CaseBase& base, Method method) : impl_(std::make_unique<Impl>(base, method)) {}
Retriever::~Retriever() = default;
Retriever::Retriever(Retriever&&) noexcept = default;
Retriever& Retriever::operator=(Retriever&&) noexcept = default;

void Retriever::prepare() const { impl_->prepare(); }

Opinion Retriever::consult(const std::vector<Value>& query, const std::function<double(double)>& weight) const {
    return impl_->consult(query, weight);
}

}  // namespace ethos::kb
