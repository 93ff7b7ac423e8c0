// Consulting the case base: the subset eligible for a query, the distance terms of each feature's
// kind (feature_kinds.hpp: the value-difference metric for categorical features, re-fitted on that
// subset; the absolute difference of the codes of the others), the K nearest,
// their weights, the vote and the intention. Two implementations of the nearest-neighbour step
// give the same answer: a brute-force scan (the reference) and nanoflann kd-trees (one per
// partition and set of present features, built on first use).
#pragma once

#include <functional>
#include <map>
#include <memory>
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

struct Opinion {
    int opinion = -1;                       // 1 accept, 0 reject, -1 no eligible case
    std::vector<std::string> intention;     // of the neighbours that agree with the opinion, sorted
    std::vector<Neighbour> neighbours;      // the K nearest, nearest first (exact ties: file order)
    double votes[2] = {0.0, 0.0};
    std::size_t subset_size = 0;
    std::vector<Value> encoded_query;       // the code as a number (categorical: -1 unknown; numeric: encoded);
                                            // ignored: the value as given
    std::string no_case;                    // when no case is eligible: why, e.g. "no case has action `LONE`"
};

enum class Method { brute_force, kd_tree };

class Retriever {
public:
    Retriever(const CaseBase& base, Method method);
    ~Retriever();
    Retriever(Retriever&&) noexcept;
    Retriever& operator=(Retriever&&) noexcept;

    // `query` is aligned with Schema::features; a missing value omits the feature from this query.
    // `weight` turns a distance into a neighbour's vote weight (the policy's `weight`).
    // A categorical value that is not a category is code −1 (at VDM distance 0 from everything);
    // text or a non-finite number in a numeric feature, or a value another kind cannot code, is
    // treated as missing. Without a value for the partition feature the query is
    // not restricted to one partition.
    // Thread-safe: Method::kd_tree builds its subsets and trees on first use, behind a lock.
    // The CaseBase must outlive the Retriever.
    Opinion consult(const std::vector<Value>& query, const std::function<double(double)>& weight) const;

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
                 Scratch& scratch) const;
    // Builds the subsets and trees of the usual query (every feature carried) in each partition
    // now, rather than on first use. Other queries still build theirs when they first come.
    void prepare() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ethos::kb
