// The findings of `ethos lint` as text (`file:line:col: warning[L00n]: message`, a case-file row
// as `file:line:`) and as JSON, sorted by where they are, then by code.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/analysis/lint.hpp"
#include "grammar/source.hpp"

namespace ethos::render {

struct LintView {
    const std::vector<analysis::Finding>& findings;
    const std::vector<analysis::Judgement>& judgements;   // aligned with findings
    const std::vector<analysis::Constraint>& constraints;
    const scenario::RunProgram& run;
    const governor::Program& program;
    const kb::CaseBase* cases;                  // may be null when there are no case findings
    const catalogue::CatalogueInfo* catalogue;      // for naming behaviour ids; may be null
    const SourceSet& sources;
    const analysis::LintOptions& options;
};

// One line per finding not allowed (`warning[L00n]`, or `error[L00n]` when denied), then the
// counts (`1 error, 2 warnings, 21 allowed`); nothing at all without findings. JSON keeps the
// allowed findings, marked.
std::string lint_text(const LintView& v);
nlohmann::ordered_json lint_json(const LintView& v);

}  // namespace ethos::render
