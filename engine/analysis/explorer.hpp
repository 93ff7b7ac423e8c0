// The exact map from characters to runs. A scenario's world sees only the behaviour the governor
// executes, and the governor sees the character only through its thresholds (trait_use.hpp), so
// at each decision the character space splits along the breakpoints of that decision's threshold
// comparisons, and nowhere else. The explorer runs the scenario once per distinct run: at every
// decision it cuts the current region at the breakpoints, rates each cell at a point inside it,
// keeps the cells that decide as the run did, and queues the others, which diverge there, for a
// run of their own. The leaves partition the space: every character lies in exactly one, and the
// leaf's run is that character's run.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "engine/analysis/region.hpp"
#include "engine/analysis/trait_use.hpp"
#include "engine/catalogue/catalogue.hpp"
#include "engine/governor/governor.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/program.hpp"
#include "ethos/result.hpp"

namespace ethos::analysis {

// One threshold comparison of one candidate at one decision: the reason a bound is where it is.
struct Constraint {
    // assessed: a trait-threshold field of the assessment (`value` indexes EvaluatorShape::trait_thresholds)
    enum class Kind : std::uint8_t { value, risk, assessed } kind = Kind::value;
    std::uint32_t scenario = 0;
    std::int64_t step = 0;
    std::uint32_t candidate = 0;     // behaviour
    std::uint32_t value = 0;         // kind value: index into governor::Program::values
    bool positive = false;           // kind value: against T_positive (else T_negative)
    // The evaluator's branch that made the comparison (std.psrb: a bend or a restriction), and its
    // label; views into the program, empty when the evaluator's verdict names no branch.
    std::string_view branch, branch_label;
    double quantity = 0;             // the utility, or the risk, or the number compared with the field
    std::uint32_t trait = 0;
    double breakpoint = 0;           // the last trait value on the low side
    bool passes_low = false;         // the check passes for trait values up to the breakpoint
};

struct Leaf {
    std::vector<Box> region;
    scenario::Trace trace;           // the run of every character in the region
    std::vector<catalogue::TimelineEntry> timeline;
};

struct Exploration {
    std::uint32_t scenario = 0;
    Box space;                       // the part of character space explored
    std::vector<Leaf> leaves;        // in the order they were found
    std::size_t runs = 0;            // scenario runs it took
    std::size_t cells = 0;           // cells rated
};

// Called for every cell rated: the decision as the trace has it, and the cell's own decision.
using CellObserver = std::function<void(std::uint32_t scenario, const scenario::DecisionRecord& at, const governor::Decision& cell)>;

class Explorer {
public:
    // `governor` and `interpreter` are used for the runs and must be built from `run`.
    Explorer(const scenario::RunProgram& run, governor::Workspace& governor, scenario::Interpreter& interpreter);
    ~Explorer();

    // The policy's shape, checked once: fails when traits reach the decision other than through
    // monotone one-trait thresholds (trait_use.hpp).
    std::optional<ShapeError> shape_error() const;

    // The leaves of `scenario` over `space` (a box of the traits' ranges; a fixed trait is a
    // one-point interval). A scenario's own `set` of a trait pins it. A policy whose decisions cut
    // the space very finely would take hours and gigabytes: past `max_cells` rated cells the
    // explorer stops and says so.
    Result<Exploration> explore(std::uint32_t scenario, const Box& space, const CellObserver& observe = {},
                                std::size_t max_cells = default_max_cells);
    static constexpr std::size_t default_max_cells = 2'000'000;

    // Why the characters `inside` and `outside`, which differ in one trait only, run apart in
    // `scenario`: the earliest threshold comparison of their runs (by step, then candidate, then
    // the evaluator's order) whose outcome differs between them and that decides, its candidate's
    // desirability differing too (a test that differs after another check already failed decides
    // nothing). As an index into constraints(); no_difference when no desirability differs (the
    // two runs decide alike). A leaf's bound
    // names the comparison that first cut the space there, which may be one that changes nothing
    // for the characters at that bound (a risk the evaluator never tests for them): `tune` gives
    // its bounds their reasons with this instead.
    std::int32_t first_difference(std::uint32_t scenario, const std::vector<double>& inside, const std::vector<double>& outside);

    // Every constraint a box bound refers to, across all explorations.
    const std::vector<Constraint>& constraints() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ethos::analysis
