// The evaluator's pool of list elements (engine/graph/list_pool.hpp): an entry is refilled only
// when no value shares it any more, so a value never changes under its holder; refilled entries
// keep their capacity (what makes steady-state evaluation allocation-free) unless it is large.
#include <doctest/doctest.h>

#include <vector>

#include "engine/graph/list_pool.hpp"

namespace ethos::test {
namespace {

using graph::ListPool;
using graph::Value;

Value numbers(ListPool& pool, std::int64_t from, std::int64_t count) {
    ListPool::Items items = pool.take();
    CHECK(items->empty());
    for (std::int64_t i = 0; i < count; ++i) items->push_back(Value::of_int(from + i));
    return Value::of_items(std::move(items));
}

TEST_CASE("list pool: an entry comes back only once no value shares it, emptied, with its capacity") {
    ListPool pool;
    Value held = numbers(pool, 0, 10);
    const std::vector<Value>* first = held.items.get();
    // While `held` lives, its elements are never handed out again.
    for (int round = 0; round < 100; ++round) {
        const Value temporary = numbers(pool, 100, 5);
        CHECK(temporary.items.get() != first);
    }
    REQUIRE(held.items->size() == 10);
    for (std::int64_t i = 0; i < 10; ++i) CHECK((*held.items)[static_cast<std::size_t>(i)].integer == i);
    // Temporaries that die at once reuse one entry: the pool stays small.
    CHECK(pool.size() <= 3);
    // Once `held` is gone, its entry is found again, emptied, its capacity kept.
    const std::size_t capacity = held.items->capacity();
    held = Value::none();
    bool reused = false;
    for (std::size_t i = 0; i < pool.size() && !reused; ++i) {
        ListPool::Items again = pool.take();
        CHECK(again->empty());
        if (again.get() == first) {
            reused = true;
            CHECK(again->capacity() == capacity);
        }
    }
    CHECK(reused);
}

TEST_CASE("list pool: nested values keep each other alive, and copies count as sharing") {
    ListPool pool;
    ListPool::Items outer = pool.take();
    outer->push_back(numbers(pool, 1, 3));
    outer->push_back(numbers(pool, 7, 2));
    const Value nested = Value::of_items(std::move(outer), graph::Kind::record, 4);
    const Value copy = nested.items->at(1);   // shares the inner list
    for (int round = 0; round < 50; ++round) (void)numbers(pool, 50, 8);
    CHECK(nested.kind == graph::Kind::record);
    CHECK(nested.ref == 4);
    REQUIRE(nested.items->size() == 2);
    CHECK((*nested.items)[0].items->at(2).integer == 3);
    CHECK(copy.items->at(0).integer == 7);
    CHECK(copy.items->at(1).integer == 8);
}

TEST_CASE("list pool: bounded in entries and in the capacity it keeps") {
    ListPool pool;
    std::vector<Value> alive;
    for (std::size_t i = 0; i < ListPool::max_entries + 40; ++i) alive.push_back(numbers(pool, 0, 1));
    CHECK(pool.size() == ListPool::max_entries);   // beyond it, lists are the caller's alone
    for (std::size_t i = 0; i < alive.size(); ++i) CHECK(alive[i].items->at(0).integer == 0);
    alive.clear();

    ListPool small;
    const std::vector<Value>* big = nullptr;
    {
        const Value v = numbers(small, 0, static_cast<std::int64_t>(ListPool::max_kept_capacity) + 1);
        big = v.items.get();
    }
    ListPool::Items again = small.take();
    CHECK(again.get() == big);
    CHECK(again->capacity() == 0);   // a long list's memory is given back, not kept
}

}  // namespace
}  // namespace ethos::test
