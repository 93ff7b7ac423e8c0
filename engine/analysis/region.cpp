#include "engine/analysis/region.hpp"

#include <algorithm>
#include <cmath>

namespace ethos::analysis {

bool Box::contains(const std::vector<double>& point) const {
    for (std::size_t t = 0; t < traits.size(); ++t)
        if (!traits[t].contains(point[t])) return false;
    return true;
}

Box whole_space(const std::vector<graph::TraitDesc>& traits) {
    Box b;
    for (const graph::TraitDesc& t : traits) b.traits.push_back({{t.lo, no_reason}, {t.hi, no_reason}});
    return b;
}

double next_up(double x, bool integer) {
    if (integer) return x + 1;
    return detail::from_order_key(detail::order_key(x) + 1) + 0.0;
}

double next_down(double x, bool integer) {
    if (integer) return x - 1;
    return detail::from_order_key(detail::order_key(x) - 1) + 0.0;
}

double simple_point(double lo, double hi, bool integer) {
    if (lo == hi) return lo;
    const double mid = lo + (hi - lo) / 2;
    for (int digits = 0; digits <= 17; ++digits) {
        const double scale = std::pow(10.0, digits);
        // The multiple of 10^-digits nearest the middle that lies in [lo, hi].
        const double near = std::round(mid * scale) / scale;
        for (double x : {near, std::ceil(lo * scale) / scale, std::floor(hi * scale) / scale})
            if (lo <= x && x <= hi) return x + 0.0;
        if (integer) break;
    }
    return integer ? std::ceil(lo) : mid;
}

std::vector<double> simple_point(const Box& box, const std::vector<graph::TraitDesc>& traits) {
    std::vector<double> out;
    for (std::size_t t = 0; t < traits.size(); ++t)
        out.push_back(simple_point(box.traits[t].lo.value, box.traits[t].hi.value, traits[t].integer));
    return out;
}

std::optional<Box> intersect(const Box& a, const Box& b) {
    Box out;
    for (std::size_t t = 0; t < a.traits.size(); ++t) {
        const Interval& x = a.traits[t];
        const Interval& y = b.traits[t];
        Interval i{x.lo.value >= y.lo.value ? x.lo : y.lo, x.hi.value <= y.hi.value ? x.hi : y.hi};
        // Keep the comparison from `a` when both agree on a bound, else any from `b`.
        if (x.lo.value == y.lo.value) i.lo = x.lo.why >= 0 || y.lo.why < 0 ? x.lo : y.lo;
        if (x.hi.value == y.hi.value) i.hi = x.hi.why >= 0 || y.hi.why < 0 ? x.hi : y.hi;
        if (i.lo.value > i.hi.value) return std::nullopt;
        out.traits.push_back(i);
    }
    return out;
}

std::vector<Box> intersect(const std::vector<Box>& a, const std::vector<Box>& b) {
    std::vector<Box> out;
    for (const Box& x : a)
        for (const Box& y : b)
            if (auto i = intersect(x, y)) out.push_back(std::move(*i));
    return out;
}

namespace {

bool same_interval(const Interval& a, const Interval& b) { return a.lo.value == b.lo.value && a.hi.value == b.hi.value; }

// The trait along which `a` and `b` touch while equal in every other trait, if any.
std::optional<std::size_t> touching(const Box& a, const Box& b, const std::vector<graph::TraitDesc>& traits) {
    std::optional<std::size_t> along;
    for (std::size_t t = 0; t < a.traits.size(); ++t) {
        if (same_interval(a.traits[t], b.traits[t])) continue;
        if (along) return std::nullopt;
        const Interval& x = a.traits[t];
        const Interval& y = b.traits[t];
        if (next_up(x.hi.value, traits[t].integer) != y.lo.value && next_up(y.hi.value, traits[t].integer) != x.lo.value)
            return std::nullopt;
        along = t;
    }
    return along;
}

}  // namespace

void simplify(std::vector<Box>& boxes, const std::vector<graph::TraitDesc>& traits) {
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < boxes.size() && !merged; ++i)
            for (std::size_t j = i + 1; j < boxes.size() && !merged; ++j)
                if (auto t = touching(boxes[i], boxes[j], traits)) {
                    Interval& x = boxes[i].traits[*t];
                    const Interval& y = boxes[j].traits[*t];
                    if (y.lo.value < x.lo.value) x.lo = y.lo;
                    if (y.hi.value > x.hi.value) x.hi = y.hi;
                    boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(j));
                    merged = true;
                }
    }
    std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
        for (std::size_t t = 0; t < a.traits.size(); ++t)
            if (a.traits[t].lo.value != b.traits[t].lo.value) return a.traits[t].lo.value < b.traits[t].lo.value;
        return false;
    });
}

}  // namespace ethos::analysis
