// Consulting the case base: the subset eligible for a query, the distance terms of each feature's
// kind (feature_kinds.hpp: the value-difference metric for categorical features, re-fitted on that
// subset; the absolute difference of the codes of the others), the neighbours (selection.hpp),
// their weights, the vote and the intention. Two implementations of the nearest-neighbour step
// give the same answer: a brute-force scan (the reference) and nanoflann kd-trees (one per
// partition and set of present features, built on first use).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/knowledge/case_base.hpp"

namespace ethos::kb {

struct Term {
    std::size_t feature = 0;    // index into Schema::features
    double value = 0.0;         // its contribution to the distance
};

struct Neighbour {
    std::size_t index = 0;      // into CaseBase::cases
    std::int64_t case_id = 0;
    double distance = 0.0;
    double weight = 0.0;
    int label = 0;
    std::string intention;
    std::vector<Term> terms;    // in summation order
};

// A sign that a query lies outside what the case base holds, in the partition the query uses (the
// cases with its partition value; all of them when it gives none): a numeric value outside the
// range of the cases' values of that feature; a value of a categorical or boolean feature that no
// case of the partition has (the value-difference metric puts an unseen category at distance 0
// from every case, so no distance shows it); or a nearest case farther than the partition's own
// cases are from theirs: each case's distance to its nearest other case of the partition, as a
// query carrying the case's features would measure it, computed once when the Retriever is made;
// the largest of them is the threshold (`far`). A flag is a report only: nothing reads it to decide.
struct Unfamiliar {
    enum class Kind : std::uint8_t { outside_range, unseen_value, far_case };
    Kind kind = Kind::outside_range;
    std::size_t feature = 0;                  // outside_range, unseen_value: index into Schema::features
    Value value;                              // outside_range, unseen_value: the query's value, as given
    double low = 0.0, high = 0.0;             // outside_range: the smallest and largest value of the partition's cases
    // unseen_value: the values the partition's cases have, in category order (the Retriever's; it
    // must outlive the flag).
    const std::vector<Value>* held = nullptr;
    std::int64_t case_id = 0;                 // far_case: the nearest case
    double distance = 0.0, threshold = 0.0;   // far_case: its distance, and the partition's largest nearest distance
};

// The partitions checked for far cases: one of more cases than this has no threshold (its
// leave-one-out distances cost the square of its size), so a far case there is never flagged.
inline constexpr std::size_t max_far_partition = 4096;

struct Opinion {
    int opinion = -1;                       // 1 accept, 0 reject, -1 no eligible case
    std::vector<std::string> intention;     // of the neighbours that agree with the opinion, sorted
    std::vector<Neighbour> neighbours;      // as the schema's selection keeps them, nearest first (exact ties: file order)
    double votes[2] = {0.0, 0.0};
    std::size_t subset_size = 0;
    std::vector<Value> encoded_query;       // the code as a number (categorical: -1 unknown; numeric: encoded);
                                            // ignored: the value as given
    std::string no_case;                    // when no case is eligible: why, e.g. "no case has action `LONE`"
    std::size_t partition_size = 0;         // the cases of the query's partition (all, when it gives none)
    std::vector<Unfamiliar> unfamiliar;     // in schema feature order, then a far case; empty on familiar ground
};

enum class Method { brute_force, kd_tree };

class Retriever {
public:
    Retriever(const CaseBase& base, Method method);
    ~Retriever();
    Retriever(Retriever&&) noexcept;
    Retriever& operator=(Retriever&&) noexcept;

    // `query` is aligned with Schema::features; a missing value omits the feature from this query.
    // `weight` turns a distance into a neighbour's vote weight (the policy's `weight`). `k`, when
    // given (at least 1), is this query's instead of the schema's.
    // A categorical value that is not a category is code −1 (at VDM distance 0 from everything);
    // text or a non-finite number in a numeric feature, or a value another kind cannot code, is
    // treated as missing. Without a value for the partition feature the query is
    // not restricted to one partition.
    // Thread-safe: Method::kd_tree builds its subsets and trees on first use, behind a lock.
    // The CaseBase must outlive the Retriever.
    Opinion consult(const std::vector<Value>& query, const std::function<double(double)>& weight,
                    std::optional<std::size_t> k = std::nullopt) const;

    // Every buffer a query needs, kept from one query to the next so that a steady stream of
    // queries allocates nothing. One scratch serves one thread at a time; it may move between
    // Retrievers. Its buffers are made on first use.
    struct Scratch {
        struct Buffers;
        std::unique_ptr<Buffers> buffers;

        Scratch();
        ~Scratch();
        Scratch(Scratch&&) noexcept;
        Scratch& operator=(Scratch&&) noexcept;
    };
    // The same Opinion, into `out`, which is overwritten completely but keeps the capacity of its
    // vectors and strings (a previous opinion is fine).
    void consult(const std::vector<Value>& query, const std::function<double(double)>& weight, Opinion& out,
                 Scratch& scratch, std::optional<std::size_t> k = std::nullopt) const;
    // Builds the subsets and trees of the usual query (every feature carried) in each partition
    // now, rather than on first use. Other queries still build theirs when they first come.
    void prepare() const;

    // The partition's far-case threshold (the largest distance of a case to its nearest other case
    // of the partition), for the query's partition value (`partition`, coded; none: every case);
    // none when the partition has fewer than two cases or more than max_far_partition.
    std::optional<double> far_threshold(std::optional<double> partition) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ethos::kb
