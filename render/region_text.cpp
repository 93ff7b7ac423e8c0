#include "render/region_text.hpp"

#include <charconv>
#include <cstdint>
#include <fmt/format.h>

#include "render/number.hpp"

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

namespace {

double parsed(const std::string& s) {
    double x = 0;
    std::from_chars(s.data(), s.data() + s.size(), x);
    return x;
}

bool six_digits(double x) { return parsed(fmt::format("{:.5e}", x)) == x; }

// The nearest number of 6 significant digits at or below `x` (`down`) or at or above it.
double rounded(double x, bool down) {
    const std::string s = fmt::format("{:.5e}", x);   // `-4.51113e+00`
    const std::size_t e = s.find('e');
    std::string digits = s.substr(0, e);
    digits.erase(digits.find('.'), 1);
    std::int64_t m = 0;
    std::from_chars(digits.data(), digits.data() + digits.size(), m);
    int exponent = 0;
    const char* from = s.data() + e + (s[e + 1] == '+' ? 2 : 1);
    std::from_chars(from, s.data() + s.size(), exponent);
    auto value = [&] { return parsed(fmt::format("{}e{}", m, exponent - 5)); };
    double y = value();
    while (down ? y > x : y < x) {   // rounded to the nearest: one step more at most
        m += down ? -1 : 1;
        y = value();
    }
    return y + 0.0;
}

}  // namespace

ShownBound shown_bound(double value, bool upper, bool integer) {
    if (integer || six_digits(value)) return {number_text(value), true};
    const double neighbour = upper ? next_up(value, false) : next_down(value, false);
    if (six_digits(neighbour)) return {number_text(neighbour), false};
    return {"≈" + number_text(rounded(value, upper)), true};
}

std::string readable_interval_text(const analysis::Interval& i, bool integer) {
    if (i.lo.value == i.hi.value) return number_text(i.lo.value);
    const ShownBound lo = shown_bound(i.lo.value, false, integer), hi = shown_bound(i.hi.value, true, integer);
    auto number = [](const ShownBound& b) { return parsed(b.text.starts_with("≈") ? b.text.substr(std::string("≈").size()) : b.text); };
    if (number(lo) > number(hi)) return interval_text(i, integer);
    return fmt::format("{}{}, {}{}", lo.closed ? "[" : "(", lo.text, hi.text, hi.closed ? "]" : ")");
}

std::string readable_box_text(const analysis::Box& box, const std::vector<graph::TraitDesc>& traits) {
    std::string out;
    for (std::size_t t = 0; t < traits.size(); ++t)
        out += fmt::format("{}{} {}", out.empty() ? "" : ", ", traits[t].name, readable_interval_text(box.traits[t], traits[t].integer));
    return out;
}

std::string readable_bound_text(const analysis::Bound& b, bool upper, std::uint32_t trait, const std::vector<graph::TraitDesc>& traits) {
    const graph::TraitDesc& t = traits[trait];
    const ShownBound shown = shown_bound(b.value, upper, t.integer);
    return fmt::format("{} {} {}", t.name, upper ? (shown.closed ? "≤" : "<") : (shown.closed ? "≥" : ">"), shown.text);
}

std::string bound_reason(const Constraint& c, bool upper, const scenario::RunProgram& run, const governor::Program& program) {
    // The box lies on the low side of the breakpoint when this is its upper bound.
    const bool passes = upper ? c.passes_low : !c.passes_low;
    const std::string& scenario = run.scenarios[c.scenario].name;
    const std::string& candidate = program.behaviours[c.candidate];
    const std::string what = c.branch_label.empty() ? std::string() : fmt::format(" (the {})", c.branch_label);
    if (c.kind == Constraint::Kind::risk)
        return fmt::format("at step {} of {}, `{}`{} has risk {}, which {} the risk threshold", c.step, scenario, candidate, what,
                           human_number(c.quantity), passes ? "is within" : "exceeds");
    if (c.kind == Constraint::Kind::assessed)
        return fmt::format("at step {} of {}, `{}`{} compares {} with the threshold `{}`, which {}", c.step, scenario, candidate, what,
                           human_number(c.quantity), program.evaluator.shape.trait_thresholds[c.value],
                           passes ? "passes" : "fails");
    const governor::ValueDesc& v = program.values[c.value];
    return fmt::format("at step {} of {}, `{}`{} has {} utility {}, which {} the {} threshold of `{}`", c.step, scenario, candidate,
                       what, v.name, human_number(c.quantity), passes ? "passes" : "fails", c.positive ? "positive" : "negative",
                       program.traits[v.trait].name);
}

}  // namespace ethos::render
