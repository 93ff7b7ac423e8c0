// The evaluation graph: the governor half of a checked program lowered to nodes. Every node keeps
// the AST expression it came from, so faults and explanations point at `file:line:col`. A `def`
// is one node however often it is used, evaluated at most once per decision (or per candidate
// when it depends on the candidate); constant subtrees are folded when the graph is built;
// functions are inlined with their parameters bound to local slots.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/graph/kernel.hpp"
#include "engine/graph/value.hpp"
#include "grammar/ast.hpp"

namespace ethos::graph {

using NodeId = std::uint32_t;
inline constexpr NodeId no_node = 0xFFFFFFFF;

enum class Op : std::uint8_t {
    constant,    // constant
    input,       // a = input index
    candidate,   // the behaviour being rated
    trait,       // a = trait index; b = its enum's index for an enum trait (the value is a member), else no_node
    local,       // slot
    shared,      // a = the def's node; cached per decision or per candidate in `slot`
    neg, not_,
    add, sub, mul, div, mod,
    eq, ne, lt, le, gt, ge,
    and_, or_, coalesce,
    cond,        // a ? b : c
    let,         // slot = a; then b
    match,       // a = subject; arms[b .. b+c)
    field,       // a = record, b = field index
    bin_field,   // a = bin, b = which (0 index, 1 lo, 2 hi, 3 mid, 4 mass)
    index,       // a = list, b = index
    list,        // args
    record,      // args in field order; b = record index
    native,      // b = the built-in's index in builtins::all() (engine/builtins/registry.hpp); args
    reduce,      // b = the reduction's index in reductions::all() (engine/reductions/registry.hpp); a = source; args = {body, where or no_node}; slot = the element variable;
                 // c = its kernel (Graph::kernels) or no_node
    state,       // the world: slot = a param or an agent's variable
    host,        // b = HostFn; args; a = catalogue index for behaviour_id. Run by the interpreter
    iterate,     // slot = a; then b, rebound to slot until it gives slot's value again, at most c times
};

// What only the scenario interpreter can do: its mailboxes, the governor and the decision it last
// made (last_*), the finished run.
enum class HostFn : std::uint8_t {
    step, receive, send, note, decide, last_recommended, last_desirability, last_acceptable, last_verdict,
    executed, recommended, timeline, behaviour_id
};

struct Pattern {
    enum class Kind : std::uint8_t { wildcard, none, value } kind = Kind::wildcard;
    Value value;   // enum member, behaviour, or literal
};

struct Arm {
    std::vector<Pattern> patterns;
    NodeId value = no_node;
};

struct Node {
    Op op = Op::constant;
    NodeId a = no_node, b = no_node, c = no_node;
    std::vector<NodeId> args;
    Value constant;
    std::uint32_t slot = 0;              // local slot, or cache slot of a shared node
    bool per_candidate = false;          // shared: cached per candidate rather than per decision
    std::string text;                    // a name to show in traces (a def's name) or a rounding mode
    const ast::Expr* origin = nullptr;   // while compiling: the expression it comes from (cleared after)
    Range range;                         // where it came from, valid when `located`
    bool located = false;
};

struct Graph {
    std::vector<Node> nodes;
    std::vector<Arm> arms;
    std::uint32_t local_slots = 0;
    std::uint32_t cache_slots = 0;
    std::vector<Kernel> kernels;         // of the reductions that have one (Node::c), kernel.hpp

    NodeId add(Node n) {
        if (n.origin) {
            n.range = n.origin->range;
            n.located = true;
        }
        nodes.push_back(std::move(n));
        return static_cast<NodeId>(nodes.size() - 1);
    }
};

// ---------------------------------------------------------------- what a graph reads

struct EnumDesc {
    std::string name;
    std::vector<std::string> members;
    std::vector<std::string> labels;
    std::vector<std::int64_t> codes;
    Range range;                         // its declaration: two modules may declare enums of one name
};

struct RecordDesc {
    std::string name;
    std::vector<std::string> fields;
};

// The shape of an input, for decoding blackboards from JSON.
struct InputType {
    enum class Kind : std::uint8_t { number, integer, boolean, string, enumeration, behaviour, record, list } kind = Kind::number;
    bool optional = false;
    std::uint32_t ref = 0;                  // enum / record index
    std::vector<InputType> parts;           // record fields, or the list element
    std::optional<double> lo, hi;           // a number's or integer's declared range
    std::optional<std::int64_t> int_lo, int_hi;   // an integer's, exactly (a double rounds past 2^53)
};

struct InputDesc {
    std::string name;
    InputType type;
    std::string doc;                        // its declared description
};

// What a graph reads and the types its values have: the program an Evaluator runs. The governor's
// program (engine/governor/program.hpp) and the scenario half's (engine/scenario/program.hpp)
// extend it with what they do with the values.
struct TraitDesc {
    std::string name;
    double lo = 0, hi = 0;
    bool integer = false;                   // declared `int in [lo, hi]`; an enum trait too
    // An enum trait (`control: Control;`): the index of its enum, whose members are its levels.
    // A character holds a level as the member's index (0 .. hi); `traits.x` is the member.
    std::optional<std::uint32_t> enumeration;
    std::vector<std::string> levels;        // an enum trait: its members' labels, by index (what users read and write)
    Range range;                            // its declaration
};

struct Program {
    Graph graph;
    std::vector<EnumDesc> enums;
    std::vector<RecordDesc> records;
    std::vector<std::string> behaviours;    // names
    std::vector<std::string> short_codes;
    std::vector<Range> behaviour_ranges;    // the declarations
    std::vector<InputDesc> inputs;
    std::vector<TraitDesc> traits;
    // The numbers a `threshold` value stands for, evaluated only when compared (Kind::threshold,
    // Evaluator::test_threshold); what each one means is the governor's (EvaluatorDesc::thresholds).
    std::vector<NodeId> thresholds;

    std::optional<std::uint32_t> behaviour(const std::string& n) const {
        for (std::uint32_t i = 0; i < behaviours.size(); ++i)
            if (behaviours[i] == n) return i;
        return std::nullopt;
    }
};

}  // namespace ethos::graph
