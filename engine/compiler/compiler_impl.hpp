// The compiler's working state, shared by its parts: the driver (compiler.cpp), nodes, types and
// expressions (compile_expressions.cpp), the governor's declarations (compile_governor.cpp) and the
// scenario half (compile_world.cpp). Internal to engine/compiler.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/compiler/compiler.hpp"
#include "engine/graph/evaluator.hpp"

namespace ethos::compiler {

// The compiler writes graphs, the governor's program and the scenario half's: their vocabulary
// is its own.
using graph::Arm;
using graph::EnumDesc;
using graph::Evaluator;
using graph::Graph;
using graph::HostFn;
using graph::InputType;
using graph::Kind;
using graph::no_node;
using graph::Node;
using graph::NodeId;
using graph::Op;
using graph::Pattern;
using graph::RecordDesc;
using graph::Value;
using governor::CharacterDesc;
using governor::EvaluatorDesc;
using governor::ExplanationDesc;
using governor::KnowledgeDesc;
using governor::RecordedDesc;
using governor::RuleDesc;
using governor::ThresholdDesc;
using governor::ValueDesc;
using scenario::AgentProgram;
using scenario::Block;
using scenario::CatalogueDesc;
using scenario::ExpectDesc;
using scenario::ParamDesc;
using scenario::RunProgram;
using scenario::ScenarioDesc;
using scenario::Stmt;
using scenario::TableDesc;
using scenario::WorldProgram;

namespace detail {

using check::Binding;
using check::SymbolKind;

class Compiler {
public:
    Compiler(const check::CheckedProgram& cp, const SourceSet& sources) : cp_(cp), sources_(sources) {}

    Result<governor::Program> run(const std::optional<std::string>& name);

    // The governor, then every world, scenario, catalogue and table of the program.
    Result<RunProgram> run_all(const std::optional<std::string>& name);

    // Every `const` of the program folded, whether or not a governor uses it.
    std::vector<ConstantFault> fold_constants();

private:
    const check::CheckedProgram& cp_;
    const SourceSet& sources_;
    governor::Program out_;
    std::string error_;
    std::vector<ConstantFault>* faults_ = nullptr;   // where fold_constants collects, instead of failing
    std::map<std::uint32_t, NodeId> defs_;         // symbol → its node (shared, or constant)
    std::map<std::uint32_t, std::uint32_t> inputs_, behaviours_;
    std::vector<std::pair<std::string, std::uint32_t>> scope_;   // locals: name → slot

    // The graph being built: the governor's, or the worlds' while the scenario half is lowered.
    Graph* target_ = &out_.graph;
    Graph& g() { return *target_; }

    // ------------------------------------------------ nodes

    NodeId constant(Value v, const ast::Expr* origin = nullptr);

    bool is_constant(NodeId id) const { return id != no_node && target_->nodes[id].op == Op::constant; }

    // Adds a node, folding it into a constant when it is a pure operation on constants. A fold
    // that would fault is left to run time, where the fault is reported with the decision.
    NodeId add(Node n);
    NodeId node(Op op, const ast::Expr* origin, NodeId a = no_node, NodeId b = no_node, NodeId c = no_node);

    std::uint32_t new_slot() { return g().local_slots++; }

    void fail(const std::string& message);

    // ------------------------------------------------ types

    void describe_types();

    // The type of a value that comes from outside (an input, a world param), with the ranges
    // written in its declaration (`declared`, when there is one) at every level.
    InputType input_type(check::TypeId t, const ast::Type* declared = nullptr) const;
    const ast::Decl* record_decl(std::uint32_t record) const;

    // ------------------------------------------------ expressions

    const Binding* binding(const ast::Expr& e) const;
    // A binding the checker always makes in a program without errors: missing, it is a bug.
    static const Binding& bound(const Binding* b);
    check::TypeId type_of(const ast::Expr& e) const;
    NodeId local(const std::string& name, const ast::Expr* origin);
    NodeId symbol(std::uint32_t index, const ast::Expr* origin);

    // A def or const: one node however often it is used.
    NodeId definition(std::uint32_t index);

    // A call of a user fn: its body with each parameter bound to a fresh local.
    NodeId inline_call(std::uint32_t fn, const std::vector<NodeId>& args, const ast::Expr* origin);

    // Arguments in parameter order, from positional and named ones.
    std::vector<const ast::Expr*> ordered(const ast::Expr& call, const std::vector<std::string>& params) const;
    NodeId native(std::uint32_t builtin, std::vector<NodeId> args, const ast::Expr* origin, std::string text = {});
    NodeId call(const ast::Expr& e);

    // A built-in's arguments in its parameters' order, a left-out named one as its default; a
    // keyword argument (a rounding mode, `by: mass`) is kept as the node's text.
    NodeId builtin_call(std::uint32_t index, const ast::Expr& e);

    // ------------------------------------------------ the scenario half's names and built-ins

    // Where the world's state lives: params in slots 0 .. n, then each agent's variables.
    struct WorldLayout {
        std::map<std::uint32_t, std::uint32_t> first_slot;   // agent (checker index) → its first var slot
        std::map<std::uint32_t, std::uint32_t> local_index;  // agent (checker index) → index in its world
    };
    const WorldLayout* world_ = nullptr;

    NodeId state(std::uint32_t slot, const ast::Expr* origin);
    NodeId host(HostFn f, std::vector<NodeId> args, const ast::Expr* origin, NodeId a = no_node);
    NodeId world_name(const Binding& b, const ast::Expr& e);
    NodeId host_call(const std::string& f, const ast::Expr& e);

    std::map<std::uint32_t, std::uint32_t> catalogues_;   // catalogue symbol → index in RunProgram
    NodeId catalogue_index(std::uint32_t symbol);
    NodeId reduce(const ast::Expr& e);
    Pattern pattern(const ast::Pattern& p);
    NodeId field(const ast::Expr& e);

    // Definitions and functions are lowered where they are first used, so lowering recurses
    // through them: bounded, like the checker, well before the end of the stack. Each level costs
    // the frames of expr(), lower() and one lower_*(), so those are kept small: each kind of
    // expression has its own function (with its own temporaries), never inlined into lower().
    static constexpr std::size_t max_depth = 2000;
    std::size_t depth_ = 0;

    NodeId expr(const ast::Expr& e);
    [[gnu::noinline]] NodeId too_deep(const ast::Expr& e);
    NodeId lower(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_literal(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_string(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_name(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_operator(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_let(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_iterate(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_match(const ast::Expr& e);
    [[gnu::noinline]] NodeId lower_list(const ast::Expr& e);

    // ------------------------------------------------ the governor

    std::uint32_t symbol_named(const ast::Expr& e) const { return bound(cp_.binding(e)).a; }

    // A constant number the checker has checked (a world's or a scenario's steps).
    double constant_number(const ast::Expr& e);
    // From the checker's descriptor: traits, characters, rules, then the governor's own parts.
    void assemble(const check::GovernorInfo& governor);

    // The evaluator's call over a local the governor sets to each candidate's assessment, and the
    // thresholds it may compare with, in the order of ThresholdDesc.
    void evaluator(const check::EvaluatorInfo& info);
    void knowledge(const check::KnowledgeInfo& info);

    // ------------------------------------------------ the scenario half

    std::map<std::uint32_t, std::uint32_t> worlds_;   // world symbol → index in RunProgram
    std::vector<WorldLayout> layouts_;
    std::uint32_t current_agent_ = 0;                  // checker index of the agent being lowered

    std::uint32_t lower_world(RunProgram& out, std::uint32_t symbol);
    std::uint32_t lower_block(RunProgram& out, const std::vector<ast::StmtPtr>& body);
    Stmt lower_stmt(RunProgram& out, const ast::Stmt& s);

    // `a.b.c op= v`: the state slot of `a`, the field path, and the new value (the read-modify-
    // write of `+=` and `-=` is ordinary arithmetic on the current value).
    void lower_assign(Stmt& st, const ast::Stmt& s);
    void lower_scenario(RunProgram& out, std::uint32_t symbol);

    std::map<std::uint32_t, std::uint32_t> scenarios_;   // scenario symbol → index in RunProgram

    void catalogues(RunProgram& out);
    void tables(RunProgram& out);
    void explanations(const std::vector<const ast::Expr*>& templates);
};

}  // namespace detail
}  // namespace ethos::compiler
