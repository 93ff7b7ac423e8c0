// Lowering the governor half to the evaluation graph. The checker has already resolved every name
// (CheckedProgram::bindings), so this pass only builds nodes: it never looks a name up by text.
#include "engine/compiler/compiler.hpp"
#include "engine/compiler/compiler_impl.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <map>

#include "engine/builtins/registry.hpp"
#include "engine/graph/evaluator.hpp"
#include "engine/graph/kernel.hpp"
#include "engine/numerics/rounding.hpp"

namespace ethos::compiler {

namespace detail {

Result<governor::Program> Compiler::run(const std::optional<std::string>& name) {
    const check::Symbol* governor = nullptr;
    std::vector<std::string> names;
    for (const check::Symbol& s : cp_.symbols) {
        if (s.kind != SymbolKind::governor) continue;
        names.push_back(s.name);
        if (!name || s.name == *name) governor = governor ? governor : &s;
    }
    if (!governor) {
        if (names.empty()) return Error{"the program declares no governor"};
        return Error{fmt::format("there is no governor named `{}`; the program has {}", name.value_or(""),
                                 fmt::join(names, ", "))};
    }
    if (!name && names.size() > 1) {
        std::vector<std::string> placed;
        for (const check::Symbol& s : cp_.symbols)
            if (s.kind == SymbolKind::governor) placed.push_back(fmt::format("`{}` at {}", s.name, sources_.position(s.range)));
        return Error{fmt::format("the program has several governors ({}); choose one with --governor", fmt::join(placed, ", "))};
    }
    const auto symbol = static_cast<std::uint32_t>(governor - cp_.symbols.data());
    const check::GovernorInfo* info = nullptr;
    for (const check::GovernorInfo& g : cp_.governors)
        if (g.symbol == symbol) info = &g;
    if (!info) return Error{fmt::format("internal: governor `{}` was not checked", governor->name)};
    out_.name = governor->name;
    describe_types();
    assemble(*info);
    if (!error_.empty()) return Error{error_};
    // The graph outlives the AST: keep source ranges, not pointers into the tree.
    for (Node& n : out_.graph.nodes) n.origin = nullptr;
    graph::compile_kernels(out_.graph);
    return std::move(out_);
}

Result<RunProgram> Compiler::run_all(const std::optional<std::string>& name) {
    auto governor = run(name);
    if (!governor) return governor.error();
    out_ = std::move(governor).value();
    RunProgram out;
    target_ = &out.graph;
    defs_.clear();
    scope_.clear();
    catalogues(out);
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
        if (cp_.symbols[i].kind == SymbolKind::world) worlds_[i] = lower_world(out, i);
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
        if (cp_.symbols[i].kind == SymbolKind::scenario) lower_scenario(out, i);
    tables(out);
    if (!error_.empty()) return Error{error_};
    for (Node& n : out.graph.nodes) n.origin = nullptr;
    graph::compile_kernels(out.graph);
    out.governor = std::move(out_);
    return out;
}

std::vector<ConstantFault> Compiler::fold_constants() {
    std::vector<ConstantFault> faults;
    faults_ = &faults;
    describe_types();
    for (std::uint32_t i = 0; i < cp_.symbols.size(); ++i)
        if (cp_.symbols[i].kind == SymbolKind::constant) (void)definition(i);
    faults_ = nullptr;
    return faults;
}

}  // namespace detail

using detail::Compiler;

Result<governor::Program> compile_governor(const check::CheckedProgram& program, const SourceSet& sources,
                                         const std::optional<std::string>& name) {
    return Compiler(program, sources).run(name);
}

std::vector<ConstantFault> fold_constants(const check::CheckedProgram& program, const SourceSet& sources) {
    return Compiler(program, sources).fold_constants();
}

Result<RunProgram> compile_run(const check::CheckedProgram& program, const SourceSet& sources,
                               const std::optional<std::string>& name) {
    return Compiler(program, sources).run_all(name);
}

std::string dump_graph(const governor::Program& program, const SourceSet& sources) {
    static const char* ops[] = {"constant", "input", "candidate", "trait", "local", "shared", "neg", "not", "add", "sub",
                                "mul",      "div",   "mod",       "eq",    "ne",    "lt",     "le",  "gt",  "ge",  "and",
                                "or",       "coalesce", "cond",   "let",   "match", "field",  "bin_field", "index", "list",
                                "record",   "native", "reduce", "state", "host", "iterate"};
    std::string out;
    Evaluator shower(program);
    for (NodeId i = 0; i < program.graph.nodes.size(); ++i) {
        const Node& n = program.graph.nodes[i];
        out += fmt::format("%{} = {}", i, ops[static_cast<int>(n.op)]);
        if (n.op == Op::constant) {
            // Appended, not `" " + temporary`: g++ 12 at -O3 reports a false -Wrestrict in std::string::insert.
            out += ' ';
            out += n.constant.kind == Kind::string ? fmt::format("{:?}", n.constant.text) : shower.to_text(n.constant);
        }
        for (NodeId x : {n.a, n.b, n.c})
            if (x != no_node && n.op != Op::input && n.op != Op::trait && n.op != Op::field && n.op != Op::bin_field &&
                n.op != Op::native && n.op != Op::reduce && n.op != Op::match && n.op != Op::record && n.op != Op::iterate)
                out += fmt::format(" %{}", x);
        if (n.op == Op::input) out += " " + program.inputs[n.a].name;
        if (n.op == Op::trait) out += " " + program.traits[n.a].name;
        if (n.op == Op::field || n.op == Op::bin_field) out += fmt::format(" %{} .{}", n.a, n.b);
        if (n.op == Op::match) out += fmt::format(" %{} arms {}", n.a, n.c);
        if (n.op == Op::reduce) out += fmt::format(" %{}", n.a);
        for (NodeId x : n.args)
            if (x != no_node) out += fmt::format(" %{}", x);
        if (n.op == Op::local || n.op == Op::let || n.op == Op::reduce) out += fmt::format(" slot {}", n.slot);
        if (n.op == Op::iterate) out += fmt::format(" %{} %{} slot {} up to {}", n.a, n.b, n.slot, n.c);
        if (n.op == Op::shared) out += fmt::format(" {} per {}", n.text, n.per_candidate ? "candidate" : "decision");
        if (n.located) {
            const SourceFile& f = sources.file(n.range.file);
            const LineCol lc = f.line_col(n.range.begin);
            out += fmt::format("  @{}:{}:{}", f.path(), lc.line, lc.column);
        }
        out += "\n";
    }
    return out;
}

}  // namespace ethos::compiler
