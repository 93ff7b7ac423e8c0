// `ethos dump --stage ast|checked|graph FILE`: the program after one stage of the pipeline.
#include "api/pipeline.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "grammar/formatter.hpp"
#include "grammar/parser.hpp"

namespace ethos::cli {

int run_dump(const Common& common, const std::string& stage, const std::string& file) {
    pipeline::Files input;
    input.roots = {file};
    input.stdlib = common.stdlib_dir;
    input.import_path = common.import_path;
    input.parse_only = stage == "ast";
    const pipeline::Checked checked = pipeline::check(input);
    const SourceSet& sources = *checked.sources;
    if (stage == "ast") {
        if (!checked.parsed.empty()) fmt::print("{}", dump_ast(checked.parsed.front().modules.front().ast, sources, true));
    } else if (checked.ok()) {
        const check::CheckedProgram& program = checked.programs.front();
        if (stage == "checked") fmt::print("{}", check::dump_checked(program, sources));
        if (stage == "graph") {
            auto g = pipeline::graph_text(program, sources);
            if (!g) {
                report_error(common, code::nothing, file, g.error().message);
                return bad_input;
            }
            fmt::print("{}", g.value());
        }
    }
    const auto [errors, warnings] = report(common, checked.diags, sources);
    (void)warnings;
    return errors > 0 ? bad_input : ok;
}

}  // namespace ethos::cli
