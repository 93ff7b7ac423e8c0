#include "engine/scenario/timeline.hpp"

namespace ethos::scenario {

std::vector<catalogue::TimelineEntry> timeline_of(const Trace& trace, const governor::Program& program) {
    std::vector<catalogue::TimelineEntry> out;
    for (const DecisionRecord& d : trace.decisions) {
        catalogue::TimelineEntry e;
        e.step = d.step;
        e.code = program.short_codes[d.decision.candidates[d.decision.executed].behaviour];
        if (d.decision.candidates.size() > 1)
            for (const governor::CandidateReport& c : d.decision.candidates)
                // A timeline writes acceptability, 0 or 1: a number desirability above 0 is 1.
                e.candidates.emplace_back(program.short_codes[c.behaviour], c.desirability > 0 ? 1 : 0);
        out.push_back(std::move(e));
    }
    return out;
}

}  // namespace ethos::scenario
