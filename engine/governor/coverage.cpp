#include "engine/governor/coverage.hpp"

#include <fmt/format.h>

namespace ethos::governor {

namespace {

using graph::Graph;
using graph::Node;
using graph::Op;

// The nodes a governor evaluates: those reachable from what it evaluates (its rules, values,
// risk, queries, weight, evaluator, explanations, recorded definitions and thresholds). Nodes that
// folding left behind are not among them.
std::vector<bool> reachable(const Program& p) {
    const Graph& g = p.graph;
    std::vector<bool> seen(g.nodes.size(), false);
    std::vector<NodeId> todo;
    auto push = [&](NodeId id) {
        if (id != no_node && id < g.nodes.size() && !seen[id]) {
            seen[id] = true;
            todo.push_back(id);
        }
    };
    for (const RuleDesc& r : p.rules) push(r.when);
    for (const ValueDesc& v : p.values) {
        push(v.utility);
        push(v.positive);
        push(v.negative);
    }
    push(p.risk);
    push(p.risk_threshold);
    push(p.rules_only);
    for (NodeId q : p.knowledge.queries) push(q);
    push(p.knowledge.weight);
    push(p.evaluator.verdict);
    for (NodeId t : p.explanations.templates) push(t);
    for (const RecordedDesc& r : p.recorded) push(r.node);
    for (NodeId a : p.evaluator.assessed) push(a);
    for (NodeId t : p.thresholds) push(t);
    while (!todo.empty()) {
        const Node& n = g.nodes[todo.back()];
        todo.pop_back();
        switch (n.op) {
            case Op::constant: case Op::input: case Op::candidate: case Op::trait: case Op::local: case Op::state: break;
            case Op::shared: case Op::neg: case Op::not_: case Op::field: case Op::bin_field: push(n.a); break;
            case Op::add: case Op::sub: case Op::mul: case Op::div: case Op::mod: case Op::eq: case Op::ne: case Op::lt:
            case Op::le: case Op::gt: case Op::ge: case Op::and_: case Op::or_: case Op::coalesce: case Op::let: case Op::iterate: case Op::index:
                push(n.a);
                push(n.b);
                break;
            case Op::cond:
                push(n.a);
                push(n.b);
                push(n.c);
                break;
            case Op::match:
                push(n.a);
                for (std::uint32_t i = n.b; i < n.b + n.c; ++i) push(g.arms[i].value);
                break;
            case Op::reduce: push(n.a); [[fallthrough]];
            case Op::list: case Op::record: case Op::native: case Op::host:
                for (NodeId arg : n.args) push(arg);
                break;
        }
    }
    return seen;
}

}  // namespace

void Coverage::note(Kind kind, CoverageItem item) {
    bool& reached = kinds_[static_cast<int>(kind)][{item.file, item.line, item.column, item.what}];
    reached = reached || item.reached;
}

void Coverage::add(const Governor& governor, const CoverageRecorder& hits) {
    const Program& p = governor.program();
    const SourceSet* sources = governor.sources();
    auto place = [&](Range r, std::string what, bool reached) {
        CoverageItem item{"", 0, 0, std::move(what), reached};
        if (sources && r.file < sources->size()) {
            const SourceFile& f = sources->file(r.file);
            const LineCol at = f.line_col(r.begin);
            item.file = f.path();
            item.line = at.line;
            item.column = at.column;
        }
        return item;
    };
    for (std::size_t i = 0; i < p.rules.size(); ++i)
        note(Kind::rule, place(p.rules[i].range, fmt::format("rule {}", p.rules[i].id), hits.rules().count(i) > 0));
    if (const kb::CaseBase* base = governor.case_base())
        for (std::size_t i = 0; i < base->cases.size(); ++i)
            note(Kind::case_, {base->path, base->cases[i].line, 0, fmt::format("case {}", base->cases[i].id), hits.cases().count(i) > 0});
    if (!sources) return;
    const std::vector<bool> live = reachable(p);
    const Graph& g = p.graph;
    for (NodeId id = 0; id < g.nodes.size(); ++id) {
        const Node& n = g.nodes[id];
        if (!live[id] || !n.located || (n.op != Op::cond && n.op != Op::match)) continue;
        // A branch stands where its expression does, when that lies inside the `if` or `match`
        // (a definition's name stands for one declared elsewhere): else where the whole does.
        auto at = [&](NodeId branch) {
            const Node& b = g.nodes[branch];
            const bool inside = b.located && b.range.file == n.range.file && b.range.begin >= n.range.begin && b.range.end <= n.range.end;
            return inside ? b.range : n.range;
        };
        if (n.op == Op::cond) {
            note(Kind::branch, place(at(n.b), "the then branch of an `if`", hits.branches().count({id, 0}) > 0));
            note(Kind::branch, place(at(n.c), "the else branch of an `if`", hits.branches().count({id, 1}) > 0));
        } else {
            for (std::uint32_t i = 0; i < n.c; ++i)
                note(Kind::branch, place(at(g.arms[n.b + i].value), fmt::format("arm {} of a `match`", i + 1), hits.branches().count({id, i}) > 0));
        }
    }
}

std::vector<CoverageItem> Coverage::items(Kind kind) const {
    std::vector<CoverageItem> out;
    for (const auto& [key, reached] : kinds_[static_cast<int>(kind)])
        out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), std::get<3>(key), reached});
    return out;
}

}  // namespace ethos::governor
