#include "engine/analysis/tune.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace ethos::analysis {

namespace {

std::optional<std::int64_t> outcome_of(const Want& want, const Leaf& leaf, const catalogue::CatalogueInfo* catalogue) {
    if (want.behaviour || want.pattern) return catalogue ? catalogue::match_catalogue(*catalogue, leaf.timeline) : std::nullopt;
    const scenario::DecisionRecord* d = leaf.trace.decision_at(want.step);
    if (!d) return std::nullopt;
    return d->decision.candidates[d->decision.executed].behaviour;
}

// The timeline a behaviour or timeline want asks for.
const catalogue::TimelinePattern* wanted_pattern(const Want& want, const catalogue::CatalogueInfo* catalogue) {
    if (want.pattern) return &*want.pattern;
    if (want.behaviour && catalogue)
        for (const catalogue::CatalogueEntry& e : catalogue->entries)
            if (e.id == *want.behaviour) return &e.pattern;
    return nullptr;
}

// Where `a` and `b` are apart, trait by trait; nothing when they meet.
std::optional<Separation> apart(const Box& a, const Box& b) {
    for (std::uint32_t t = 0; t < a.traits.size(); ++t) {
        if (a.traits[t].hi.value < b.traits[t].lo.value) return Separation{t, a.traits[t].hi, b.traits[t].lo, true};
        if (b.traits[t].hi.value < a.traits[t].lo.value) return Separation{t, a.traits[t].lo, b.traits[t].hi, false};
    }
    return std::nullopt;
}

std::vector<Separation> separations(const std::vector<Box>& left, const std::vector<Box>& right) {
    std::vector<Separation> out;
    for (const Box& a : left)
        for (const Box& b : right) {
            auto s = apart(a, b);
            if (!s) continue;
            const bool seen = std::any_of(out.begin(), out.end(), [&](const Separation& x) {
                return x.trait == s->trait && x.left.value == s->left.value && x.right.value == s->right.value &&
                       x.left.why == s->left.why && x.right.why == s->right.why;
            });
            if (!seen) out.push_back(*s);
        }
    return out;
}

std::vector<Departure> departures(const Exploration& ex, const catalogue::TimelinePattern& pattern, const std::vector<graph::TraitDesc>& traits) {
    std::vector<Departure> out;
    for (const Leaf& leaf : ex.leaves) {
        // A leaf that matches the pattern still misses the id when an earlier entry matches first.
        const std::size_t i = catalogue::first_mismatch(pattern, leaf.timeline).value_or(pattern.entries.size());
        Departure d;
        d.index = i;
        if (i < leaf.timeline.size()) {
            d.step = leaf.timeline[i].step;
            d.got = catalogue::timeline_text({leaf.timeline[i]});
        }
        if (i < pattern.entries.size()) {
            catalogue::TimelinePattern one;
            one.entries = {pattern.entries[i]};
            d.wanted = catalogue::pattern_text(one);
            if (!d.step) d.step = pattern.entries[i].step;
        }
        auto same = std::find_if(out.begin(), out.end(), [&](const Departure& x) { return x.index == d.index && x.got == d.got && x.wanted == d.wanted; });
        if (same == out.end()) same = out.insert(out.end(), std::move(d));
        same->region.insert(same->region.end(), leaf.region.begin(), leaf.region.end());
    }
    for (Departure& d : out) simplify(d.region, traits);
    std::sort(out.begin(), out.end(), [](const Departure& a, const Departure& b) { return std::tie(a.index, a.got) < std::tie(b.index, b.got); });
    return out;
}

const Leaf* leaf_at(const Exploration& ex, const std::vector<double>& point) {
    for (const Leaf& leaf : ex.leaves)
        for (const Box& b : leaf.region)
            if (b.contains(point)) return &leaf;
    return nullptr;
}

// Gives the bounds of the answer's boxes their reasons, once the boxes are final.
struct Attribution {
    const std::vector<const Exploration*>& explorations;
    const std::vector<Want>& wants;
    const catalogue::CatalogueInfo* catalogue;
    const std::vector<graph::TraitDesc>& traits;
    Explorer& explorer;
    const std::vector<double>& representative;

    // In the scenario of the first want that one side gives and the other misses, else of the
    // first whose run differs: a bound of the region may also part two boxes of it.
    std::int32_t across_wants(const std::vector<double>& inside, const std::vector<double>& outside) {
        for (std::size_t i = 0; i < wants.size(); ++i) {
            const Leaf* in = leaf_at(*explorations[i], inside);
            const Leaf* out = leaf_at(*explorations[i], outside);
            if (in && out && satisfies(wants[i], *in, catalogue) != satisfies(wants[i], *out, catalogue))
                return explorer.first_difference(wants[i].scenario, inside, outside);
        }
        for (const Want& w : wants)
            if (const std::int32_t why = explorer.first_difference(w.scenario, inside, outside); why != no_difference) return why;
        return no_difference;
    }

    // `scenario`: the one the box is a region of; none for the region of all the wants.
    void box(Box& box, std::optional<std::uint32_t> scenario) {
        const std::vector<double> at = probe_point(box, representative, traits);
        for (std::size_t t = 0; t < traits.size(); ++t)
            for (bool upper : {false, true}) {
                Bound& bound = upper ? box.traits[t].hi : box.traits[t].lo;
                if (bound.why < 0) continue;   // the trait's range, or a fixed trait
                std::vector<double> inside = at, outside = at;
                inside[t] = bound.value;
                outside[t] = upper ? next_up(bound.value, traits[t].integer) : next_down(bound.value, traits[t].integer);
                bound.why = scenario ? explorer.first_difference(*scenario, inside, outside) : across_wants(inside, outside);
            }
    }

    void boxes(std::vector<Box>& boxes, std::optional<std::uint32_t> scenario) {
        for (Box& b : boxes) box(b, scenario);
    }
};

}  // namespace

std::vector<double> probe_point(const Box& box, const std::vector<double>& representative, const std::vector<graph::TraitDesc>& traits) {
    std::vector<double> at = simple_point(box, traits);
    if (representative.size() == traits.size())
        for (std::size_t t = 0; t < traits.size(); ++t)
            if (box.traits[t].contains(representative[t])) at[t] = representative[t];
    return at;
}

bool satisfies(const Want& want, const Leaf& leaf, const catalogue::CatalogueInfo* catalogue) {
    // A behaviour is the first catalogue entry the run matches, not any entry it matches.
    if (want.behaviour) return catalogue && catalogue::match_catalogue(*catalogue, leaf.timeline) == want.behaviour;
    if (want.pattern) return catalogue::matches(*want.pattern, leaf.timeline);
    const scenario::DecisionRecord* d = leaf.trace.decision_at(want.step);
    return d && d->decision.candidates[d->decision.executed].behaviour == want.action;
}

TuneAnswer tune(const std::vector<const Exploration*>& explorations, const std::vector<Want>& wants,
                const catalogue::CatalogueInfo* catalogue, const std::vector<graph::TraitDesc>& traits, Explorer& explorer) {
    TuneAnswer out;
    for (std::size_t i = 0; i < wants.size(); ++i) {
        WantAnswer w;
        std::map<std::optional<std::int64_t>, std::vector<Box>> by_outcome;
        for (const Leaf& leaf : explorations[i]->leaves) {
            auto& boxes = by_outcome[outcome_of(wants[i], leaf, catalogue)];
            boxes.insert(boxes.end(), leaf.region.begin(), leaf.region.end());
            if (satisfies(wants[i], leaf, catalogue)) w.region.insert(w.region.end(), leaf.region.begin(), leaf.region.end());
        }
        simplify(w.region, traits);
        for (auto& [id, boxes] : by_outcome) {
            simplify(boxes, traits);
            w.outcomes.push_back({id, std::move(boxes)});
        }
        // std::nullopt sorts first in the map; list it last.
        std::rotate(w.outcomes.begin(), std::find_if(w.outcomes.begin(), w.outcomes.end(), [](const Outcome& o) { return o.id.has_value(); }),
                    w.outcomes.end());
        if (w.region.empty()) {
            out.impossible.push_back(i);
            if (const catalogue::TimelinePattern* p = wanted_pattern(wants[i], catalogue)) w.departures = departures(*explorations[i], *p, traits);
        }
        out.wants.push_back(std::move(w));
    }
    if (wants.empty()) return out;
    if (out.impossible.empty()) {
        std::vector<Box> region = out.wants[0].region;
        for (std::size_t k = 1; k < wants.size() && !out.conflict; ++k) {
            std::vector<Box> next = intersect(region, out.wants[k].region);
            simplify(next, traits);
            if (next.empty()) {
                // The conflict: one earlier want alone if there is one, else all the earlier ones.
                Conflict c;
                c.right = k;
                for (std::size_t i = 0; i < k && c.left.empty(); ++i)
                    if (intersect(out.wants[i].region, out.wants[k].region).empty()) c.left = {i};
                if (c.left.empty())
                    for (std::size_t i = 0; i < k; ++i) c.left.push_back(i);
                out.conflict = std::move(c);
            } else {
                region = std::move(next);
            }
        }
        if (!out.conflict) {
            out.region = std::move(region);
            // The representative sits in the widest box, far from the breakpoints where it can.
            auto volume = [&](const Box& b) {
                double v = 1;
                for (std::size_t t = 0; t < traits.size(); ++t)
                    if (traits[t].hi > traits[t].lo) v *= (b.traits[t].hi.value - b.traits[t].lo.value) / (traits[t].hi - traits[t].lo);
                return v;
            };
            const Box* widest = &out.region.front();
            for (const Box& b : out.region)
                if (volume(b) > volume(*widest)) widest = &b;
            out.representative = simple_point(*widest, traits);
        }
    }
    // The reasons come last: the explorer's cuts name the comparison that first cut the space at
    // a bound, not the one that parts the characters on its two sides.
    Attribution why{explorations, wants, catalogue, traits, explorer, out.representative};
    for (std::size_t i = 0; i < wants.size(); ++i) {
        WantAnswer& w = out.wants[i];
        why.boxes(w.region, wants[i].scenario);
        for (Outcome& o : w.outcomes) why.boxes(o.region, wants[i].scenario);
        for (Departure& d : w.departures) why.boxes(d.region, wants[i].scenario);
    }
    why.boxes(out.region, std::nullopt);
    if (out.conflict) {
        Conflict& c = *out.conflict;
        std::vector<Box> left = out.wants[c.left[0]].region;
        for (std::size_t i = 1; i < c.left.size(); ++i) {
            left = intersect(left, out.wants[c.left[i]].region);
            simplify(left, traits);
        }
        c.separations = separations(left, out.wants[c.right].region);
    }
    return out;
}

}  // namespace ethos::analysis
