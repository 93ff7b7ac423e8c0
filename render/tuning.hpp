// The answer of `ethos tune` as text and as JSON: the region (or the conflict), a representative
// character, and for each want the bounds it imposes with the threshold comparison behind each.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/analysis/tune.hpp"

namespace ethos::render {

struct TuningView {
    const analysis::TuneAnswer& answer;
    const std::vector<analysis::Want>& wants;
    const std::vector<analysis::Constraint>& constraints;
    const scenario::RunProgram& run;
    const governor::Program& program;
    const catalogue::CatalogueInfo* catalogue;   // for naming behaviour ids; may be null
    // `ethos run FILE` with the flags that load the same program (--policy, --kb), which the answer
    // completes into a command per wanted scenario; empty: it gives the `--set` flags alone.
    std::string rerun;
};

// The commands that run the representative in each scenario wanted, in the order first wanted:
// `rerun --scenario NAME --set TRAIT=VALUE …` (empty without a representative or a `rerun`).
std::vector<std::string> rerun_commands(const TuningView& v);

std::string tuning_text(const TuningView& v);
nlohmann::ordered_json tuning_json(const TuningView& v);

}  // namespace ethos::render
