// The element vectors of the lists and records an evaluator builds, recycled. A value shares its
// elements (Value::items); once no value refers to an entry any more, only the pool does, and the
// entry is refilled in place, its vector keeping its capacity: building a list or a record then
// allocates nothing in steady state. Per evaluator, so per thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "engine/graph/value.hpp"

namespace ethos::graph {

class ListPool {
public:
    using Items = std::shared_ptr<std::vector<Value>>;

    // An empty vector to fill, shared with nothing yet; once filled, hand it to Value::of_items.
    Items take() {
        const std::size_t probes = std::min(entries_.size(), max_probes);
        for (std::size_t i = 0; i < probes; ++i) {
            Items& e = entries_[next_];
            next_ = next_ + 1 == entries_.size() ? 0 : next_ + 1;
            if (e.use_count() != 1) continue;
            // The last value that shared it may have gone on another thread: its release (the
            // count's decrement) happens before what we write now.
            std::atomic_thread_fence(std::memory_order_acquire);
            if (e->capacity() > max_kept_capacity) std::vector<Value>().swap(*e);   // a long list's memory is not kept
            else e->clear();
            return e;
        }
        // Every entry probed is still in use: a new one, kept while the pool has room.
        auto fresh = std::make_shared<std::vector<Value>>();
        if (entries_.size() < max_entries) entries_.push_back(fresh);
        return fresh;
    }

    std::size_t size() const { return entries_.size(); }

    // Bounds on what a pool keeps: how many vectors, and of what capacity (so at most about
    // max_entries · max_kept_capacity values), and how many entries one take() looks at.
    static constexpr std::size_t max_entries = 256;
    static constexpr std::size_t max_kept_capacity = 256;
    static constexpr std::size_t max_probes = 32;

private:
    std::vector<Items> entries_;
    std::size_t next_ = 0;
};

}  // namespace ethos::graph
