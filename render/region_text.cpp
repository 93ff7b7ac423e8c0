#include "render/region_text.hpp"

#include <fmt/format.h>

namespace ethos::render {

using analysis::Constraint;
using analysis::next_down;
using analysis::next_up;

std::string number_text(double x) { return fmt::format("{}", x + 0.0); }

namespace {

// The shorter of `x` written closed and its neighbour written open.
std::pair<std::string, bool> shortest(double x, double neighbour) {
    const std::string closed = number_text(x), open = number_text(neighbour);
    return open.size() < closed.size() ? std::pair{open, false} : std::pair{closed, true};
}

}  // namespace

std::string interval_text(const analysis::Interval& i, bool integer) {
    if (i.lo.value == i.hi.value) return number_text(i.lo.value);
    if (integer) return fmt::format("[{}, {}]", number_text(i.lo.value), number_text(i.hi.value));
    const auto [lo, lo_closed] = shortest(i.lo.value, next_down(i.lo.value, false));
    const auto [hi, hi_closed] = shortest(i.hi.value, next_up(i.hi.value, false));
    return fmt::format("{}{}, {}{}", lo_closed ? "[" : "(", lo, hi, hi_closed ? "]" : ")");
}

std::string box_text(const analysis::Box& box, const std::vector<graph::TraitDesc>& traits) {
    std::string out;
    for (std::size_t t = 0; t < traits.size(); ++t)
        out += fmt::format("{}{} {}", out.empty() ? "" : ", ", traits[t].name, interval_text(box.traits[t], traits[t].integer));
    return out;
}

std::string point_text(const std::vector<double>& point, const std::vector<graph::TraitDesc>& traits) {
    std::string out;
    for (std::size_t t = 0; t < traits.size() && t < point.size(); ++t)
        out += fmt::format("{}{} {}", out.empty() ? "" : ", ", traits[t].name, number_text(point[t]));
    return out;
}

std::string bound_text(const analysis::Bound& b, bool upper, std::uint32_t trait, const std::vector<graph::TraitDesc>& traits) {
    const graph::TraitDesc& t = traits[trait];
    if (t.integer) return fmt::format("{} {} {}", t.name, upper ? "≤" : "≥", number_text(b.value));
    const auto [text, closed] = upper ? shortest(b.value, next_up(b.value, false)) : shortest(b.value, next_down(b.value, false));
    return fmt::format("{} {} {}", t.name, upper ? (closed ? "≤" : "<") : (closed ? "≥" : ">"), text);
}

std::string bound_reason(const Constraint& c, bool upper, const scenario::RunProgram& run, const governor::Program& program) {
    // The box lies on the low side of the breakpoint when this is its upper bound.
    const bool passes = upper ? c.passes_low : !c.passes_low;
    const std::string& scenario = run.scenarios[c.scenario].name;
    const std::string& candidate = program.behaviours[c.candidate];
    const std::string what = c.branch_label.empty() ? std::string() : fmt::format(" (the {})", c.branch_label);
    if (c.kind == Constraint::Kind::risk)
        return fmt::format("at step {} of {}, `{}`{} has risk {}, which {} the risk threshold", c.step, scenario, candidate, what,
                           number_text(c.quantity), passes ? "is within" : "exceeds");
    const governor::ValueDesc& v = program.values[c.value];
    return fmt::format("at step {} of {}, `{}`{} has {} utility {}, which {} the {} threshold of `{}`", c.step, scenario, candidate,
                       what, v.name, number_text(c.quantity), passes ? "passes" : "fails", c.positive ? "positive" : "negative",
                       program.traits[v.trait].name);
}

}  // namespace ethos::render
