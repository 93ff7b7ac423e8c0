// Run-time values (engine/graph/value.hpp): a value a run builds step by step can nest as deep as
// the run is long (a record that contains itself, `c = Chain(next: c)` at each of 10^6 steps).
// Destroying one takes it apart without recursing, and leaves alone what another value shares.
#include <doctest/doctest.h>

#include <vector>

#include "engine/graph/evaluator.hpp"
#include "engine/graph/format.hpp"
#include "engine/graph/graph.hpp"
#include "engine/graph/value.hpp"

namespace ethos::test {

using graph::Kind;
using graph::Value;

namespace {

// `depth` records, each the only field of the next, around `inner`.
Value chain(std::size_t depth, Value inner) {
    Value v = std::move(inner);
    for (std::size_t i = 0; i < depth; ++i) v = Value::of_list({std::move(v)}, Kind::record);
    return v;
}

}  // namespace

TEST_CASE("values: a value nested a million levels deep is destroyed without a stack overflow") {
    { Value deep = chain(1'000'000, Value::of_int(7)); }   // once a SIGSEGV: one frame per level
    // Wide and deep at once: a list of deep records, each beside flat ones.
    {
        std::vector<Value> items;
        for (int i = 0; i < 4; ++i) {
            items.push_back(chain(200'000, Value::of_string("leaf")));
            items.push_back(Value::of_int(i));
            items.push_back(Value::of_list({}));
        }
        Value wide = Value::of_list(std::move(items));
    }
    CHECK(true);
}

TEST_CASE("values: destroying a value leaves a part another value shares intact") {
    Value shared = chain(3, Value::of_string("kept"));
    {
        Value holder = Value::of_list({shared, chain(100'000, shared), Value::of_int(1)});
        CHECK(holder.items->size() == 3);
    }
    // `shared` still has its three levels and its string, after its copies inside `holder` went.
    const Value* v = &shared;
    for (int i = 0; i < 3; ++i) {
        REQUIRE(v->kind == Kind::record);
        REQUIRE(v->items->size() == 1);
        v = &v->items->front();
    }
    CHECK(v->kind == Kind::string);
    CHECK(v->text == "kept");
    CHECK(graph::equal(shared, chain(3, Value::of_string("kept"))));
}

// `==` and the printer walk a value too: past a few hundred levels they keep the pairs and lists
// still open on the heap, so a deep value compares and prints as a shallow one does.
TEST_CASE("values: values a million levels deep compare with == and print, without a stack overflow") {
    const Value a = chain(1'000'000, Value::of_int(7)), b = chain(1'000'000, Value::of_int(7)), c = chain(1'000'000, Value::of_int(8));
    CHECK(graph::equal(a, b));
    CHECK_FALSE(graph::equal(a, c));
    CHECK_FALSE(graph::equal(a, chain(999'999, Value::of_int(7))));
    const graph::Program program;
    const std::string text = graph::language_text(chain(300'000, Value::of_list({Value::of_string("x"), Value::of_int(1)})), program);
    CHECK(text.size() == 300'000 * 2 + std::string("['x', 1]").size());
    CHECK(text.substr(299'998, 12) == "((['x', 1]))");
    CHECK(graph::language_text(chain(2, Value::of_list({Value::of_string("x"), Value::none()})), program) == "((['x', none]))");
}

}  // namespace ethos::test
