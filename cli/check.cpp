// `ethos check FILE…`: load, parse and check each file with everything it imports.
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/checker/program.hpp"

namespace ethos::cli {

int run_check(const Common& common, const std::vector<std::string>& files, bool deny_warnings) {
    SourceSet sources;
    Diagnostics diags;
    for (const std::string& file : files) {
        check::Program program = check::load_program(sources, file, {common.stdlib_dir}, diags);
        if (program.modules.empty()) continue;
        check::check_program(std::move(program), sources, {}, diags);
    }
    const auto [errors, warnings] = report(common, diags, sources);
    if (common.error_format == "text" && errors + warnings > 0)
        fmt::print(stderr, "ethos: {} and {} checking {}\n", plural(errors, "error"), plural(warnings, "warning"),
                   plural(files.size(), "file"));
    return errors == 0 && (warnings == 0 || !deny_warnings) ? ok : bad_input;
}

}  // namespace ethos::cli
