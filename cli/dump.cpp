// `ethos dump --stage ast|checked FILE`: the program after one stage of the pipeline.
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/checker/program.hpp"
#include "engine/graph/compiler.hpp"
#include "grammar/formatter.hpp"
#include "grammar/parser.hpp"

namespace ethos::cli {

int run_dump(const Common& common, const std::string& stage, const std::string& file) {
    SourceSet sources;
    Diagnostics diags;
    check::Program program = check::load_program(sources, file, {common.stdlib_dir}, diags);
    if (stage == "ast") {
        if (!program.modules.empty()) fmt::print("{}", dump_ast(program.modules.front().ast, sources, true));
    } else if (!program.modules.empty()) {
        check::CheckedProgram checked = check::check_program(std::move(program), sources, {}, diags);
        if (!diags.has_errors() && stage == "checked") fmt::print("{}", check::dump_checked(checked, sources));
        if (!diags.has_errors() && stage == "graph") {
            auto g = graph::compile_governor(checked, sources);
            if (!g) {
                fmt::print(stderr, "{}: error: {}\n", file, g.error().message);
                return bad_input;
            }
            fmt::print("{}", graph::dump_graph(g.value(), sources));
        }
    }
    const auto [errors, warnings] = report(common, diags, sources);
    (void)warnings;
    return errors > 0 ? bad_input : ok;
}

}  // namespace ethos::cli
