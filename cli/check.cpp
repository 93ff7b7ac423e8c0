// `ethos check FILE…`: load, parse and check each file with everything it imports.
#include <set>
#include <string>

#include "api/pipeline.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"

namespace ethos::cli {

namespace {

// What a clean check covered, so that "nothing printed" never hides "nothing checked": the files
// (the standard library's modules apart), their declarations, and the case bases with their cases.
std::string checked_summary(const pipeline::Checked& checked, const pipeline::CompileCheck& compiled, std::size_t roots) {
    std::set<std::string> seen;   // a module imported by several roots counts once
    std::size_t modules = 0, declarations = 0, stdlib = 0;
    for (const check::CheckedProgram& program : checked.programs)
        for (const check::Module& m : program.program.modules) {
            if (!seen.insert(m.path.empty() ? checked.sources->file(m.file).path() : m.path.string()).second) continue;
            if (m.stdlib) {
                ++stdlib;
                continue;
            }
            ++modules;
            for (const ast::Decl& d : m.ast.decls) declarations += d.kind == ast::DeclKind::import ? 0 : 1;
        }
    std::string out = fmt::format("ethos: checked {}: {} with {}", plural(roots, "file"), plural(modules, "module"),
                                  plural(declarations, "declaration"));
    if (stdlib > 0) out += fmt::format(" (and {} of the standard library)", plural(stdlib, "module"));
    std::size_t cases = 0;
    for (const pipeline::CaseBaseChecked& c : compiled.case_bases) cases += c.cases;
    if (!compiled.case_bases.empty())
        out += fmt::format(", {} of {}", plural(compiled.case_bases.size(), "case base"), plural(cases, "case"));
    return out + "; no problems";
}

}  // namespace

int run_check(const Common& common, const std::vector<std::string>& files, const CheckOptions& o) {
    pipeline::Files input;
    input.roots = files;
    input.stdlib = common.stdlib_dir;
    input.import_path = common.import_path;
    if (!o.policy.empty()) input.policy_override = o.policy;
    const pipeline::Checked checked = pipeline::check(input);
    auto [errors, warnings] = report(common, checked.diags, *checked.sources);
    // A program that checks is compiled too, for what only its folding finds (a constant that
    // faults), and its case bases are loaded.
    pipeline::CompileCheck compiled;
    if (errors == 0) {
        compiled = pipeline::compile_check(checked);
        errors += report(common, compiled.problems, 0).first;
    }
    if (common.error_format != "text") return errors == 0 && (warnings == 0 || !o.deny_warnings) ? ok : bad_input;
    if (errors + warnings > 0)
        fmt::print(stderr, "ethos: {} and {} checking {}\n", plural(errors, "error"), plural(warnings, "warning"),
                   plural(files.size(), "file"));
    else if (!o.quiet)
        fmt::print("{}\n", checked_summary(checked, compiled, files.size()));
    return errors == 0 && (warnings == 0 || !o.deny_warnings) ? ok : bad_input;
}

}  // namespace ethos::cli
