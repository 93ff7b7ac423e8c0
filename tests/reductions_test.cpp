// The reductions' table (engine/reductions/registry.hpp): what docs/language.md lists, and what
// the trait analysis reads of it.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/analysis/trait_use.hpp"
#include "engine/reductions/registry.hpp"
#include "golden.hpp"

namespace ethos::test {

// The section is rewritten, not compared, when ETHOS_UPDATE_BUILTINS_DOCS is set:
// tools/update-builtins-docs runs this test so, as it runs the built-ins' one.
TEST_CASE("docs: the reductions section of docs/language.md is the one written from the table") {
    const std::filesystem::path path = source_dir() / "docs" / "language.md";
    std::string page = read_file(path);
    const std::size_t begin = page.find(reductions::reference_begin);
    const std::size_t end = page.find(reductions::reference_end, begin == std::string::npos ? 0 : begin);
    REQUIRE_MESSAGE(begin != std::string::npos, "docs/language.md has no line ", std::string(reductions::reference_begin));
    REQUIRE_MESSAGE(end != std::string::npos, "docs/language.md has no line ", std::string(reductions::reference_end));
    const std::size_t length = end + reductions::reference_end.size() - begin;
    const std::string expected = reductions::reference_section();
    if (std::getenv("ETHOS_UPDATE_BUILTINS_DOCS")) {
        page.replace(begin, length, expected);
        std::ofstream(path, std::ios::binary) << page;
        MESSAGE("rewrote the reductions section of ", path.string());
        return;
    }
    const std::string actual = page.substr(begin, length);
    CHECK_MESSAGE(actual == expected, "docs/language.md's reductions differ from the table; run tools/update-builtins-docs:\n",
                  line_diff(expected, actual));
}

TEST_CASE("reductions: every entry is whole, found by its name, and a kernel's form is all there or absent") {
    CHECK(reductions::all().size() >= 9);
    for (std::uint32_t i = 0; i < reductions::all().size(); ++i) {
        const reductions::Reduction& r = reductions::at(i);
        CAPTURE(std::string(r.name));
        CHECK(reductions::find(r.name) == i);
        CHECK((r.start && r.step && r.finish));
        CHECK((r.kernel_step == nullptr) == (r.kernel_finish == nullptr));
        CHECK_FALSE((r.kernel() && r.body == reductions::Body::any));   // a kernel's body is a double
        CHECK_FALSE(r.signature.empty());
        CHECK_FALSE(r.doc.empty());
    }
    CHECK_FALSE(reductions::find("len"));
    CHECK(reductions::names().starts_with("sum, max, min, argmax, argmin, count, any, all, map"));
}

TEST_CASE("reductions: product multiplies in ints while every value is one, gives 1 of nothing, and faults on overflow") {
    const reductions::Reduction& product = reductions::at(*reductions::find("product"));
    graph::ListPool pool;
    auto run = [&](std::vector<graph::Value> bodies, std::string& fault) {
        reductions::State s;
        product.start(s, pool);
        for (graph::Value& v : bodies)
            if (const char* f = product.step(s, std::move(v), graph::Value::none())) {
                fault = f;
                return graph::Value::none();
            }
        return product.finish(s, true, fault);
    };
    std::string fault;
    const graph::Value none = run({}, fault);
    CHECK((none.kind == graph::Kind::integer && none.integer == 1));
    const graph::Value ints = run({graph::Value::of_int(3), graph::Value::of_int(-4), graph::Value::of_int(5)}, fault);
    CHECK((ints.kind == graph::Kind::integer && ints.integer == -60));
    const graph::Value mixed = run({graph::Value::of_int(3), graph::Value::of_number(0.5)}, fault);
    CHECK((mixed.kind == graph::Kind::number && mixed.number == 1.5));
    CHECK(fault.empty());
    (void)run({graph::Value::of_int(std::int64_t{1} << 62), graph::Value::of_int(4)}, fault);
    CHECK(fault == "integer overflow in the product");
    fault.clear();
    (void)run({graph::Value::of_number(1e200), graph::Value::of_number(1e200)}, fault);
    CHECK(fault == "the product is inf");
    CHECK(product.monotone == reductions::Monotone::opaque);   // a negative factor reverses the order
}

namespace {

graph::NodeId add(graph::Graph& g, graph::Op op, graph::NodeId a = graph::no_node, std::vector<graph::NodeId> args = {}) {
    graph::Node n;
    n.op = op;
    n.a = a;
    n.args = std::move(args);
    g.nodes.push_back(std::move(n));
    return static_cast<graph::NodeId>(g.nodes.size() - 1);
}

}  // namespace

TEST_CASE("trait use: a reduction is as monotone in its body as its entry says, while its source and filter are trait-free") {
    graph::Graph g;
    const graph::NodeId trait = add(g, graph::Op::trait, 0);   // trait 0
    const graph::NodeId source = add(g, graph::Op::input);
    const graph::NodeId falling = add(g, graph::Op::neg, trait);
    auto reduce = [&](const char* name, graph::NodeId over, graph::NodeId body, graph::NodeId where = graph::no_node) {
        const graph::NodeId id = add(g, graph::Op::reduce, over, {body, where});
        g.nodes[id].b = *reductions::find(name);
        return analysis::trait_use(g, id);
    };
    CHECK(reduce("sum", source, trait).traits == 1);
    CHECK(reduce("sum", source, trait).monotone);
    CHECK(reduce("max", source, falling).monotone);   // falling throughout is still one direction
    CHECK(reduce("min", source, trait).monotone);
    CHECK_FALSE(reduce("argmax", source, trait).monotone);   // an element, not a value of the body
    CHECK_FALSE(reduce("sum", source, trait, trait).monotone);   // the filter depends on the trait
    CHECK_FALSE(reduce("sum", trait, trait).monotone);           // so does the source
    CHECK(reduce("count", source, source).traits == 0);
}

}  // namespace ethos::test
