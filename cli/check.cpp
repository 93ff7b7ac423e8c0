// `ethos check FILE…`: load, parse and check each file with everything it imports.
#include "api/pipeline.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"

namespace ethos::cli {

int run_check(const Common& common, const std::vector<std::string>& files, bool deny_warnings) {
    pipeline::Files input;
    input.roots = files;
    input.stdlib = common.stdlib_dir;
    input.import_path = common.import_path;
    const pipeline::Checked checked = pipeline::check(input);
    auto [errors, warnings] = report(common, checked.diags, *checked.sources);
    // A program that checks is compiled too, for what only its folding finds (a constant that faults).
    if (errors == 0) {
        const std::vector<Problem> compiled = pipeline::compile_problems(checked);
        errors += report(common, compiled, 0).first;
    }
    if (common.error_format == "text" && errors + warnings > 0)
        fmt::print(stderr, "ethos: {} and {} checking {}\n", plural(errors, "error"), plural(warnings, "warning"),
                   plural(files.size(), "file"));
    return errors == 0 && (warnings == 0 || !deny_warnings) ? ok : bad_input;
}

}  // namespace ethos::cli
