#include "api/pipeline.hpp"

#include <fmt/format.h>

#include <cctype>
#include <set>

#include "engine/compiler/compiler.hpp"
#include "engine/knowledge/case_base.hpp"
#include "grammar/code_log.hpp"

namespace ethos::pipeline {

namespace {

// The docs promise that constants are computed when the program is compiled: one that cannot be
// is an error of checking (E0389), whether or not a governor uses it, rather than a fault of every
// decision that reaches it.
void fold_constants(const check::CheckedProgram& program, const SourceSet& sources, Diagnostics& diags) {
    for (const compiler::ConstantFault& f : compiler::fold_constants(program, sources)) {
        Diagnostic& d = diags.error("E0389", f.where, fmt::format("constant `{}` cannot be computed: {}", f.constant, f.message),
                                    "a constant is computed once, when the program is compiled: as it is, every decision "
                                    "that used it would fail");
        if (f.elsewhere) d.notes.push_back({f.declared, fmt::format("`{}` is declared here", f.constant)});
    }
}

}  // namespace

Checked check(const Files& files) {
    Checked out;
    check::LoadOptions load;
    load.stdlib_dir = files.stdlib;
    load.policy_override = files.policy_override;
    load.import_path = files.import_path;
    load.root_regular_only = files.roots_regular_only;
    if (!files.memory.empty()) load.files = &files.memory;
    // Said once, naming the flag, rather than at every scenario's `policy` line.
    if (files.policy_override && files.memory.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(*files.policy_override, ec)) {
            const std::string shown = files.policy_override->string();
            out.diags.file_error("E0200", "--policy " + shown,
                                 fmt::format("cannot read `{}`: {}", shown, std::filesystem::exists(*files.policy_override, ec) ? "not a regular file" : "no such file"));
            return out;
        }
    }
    for (const std::string& root : files.roots) {
        check::Program program = check::load_program(*out.sources, root, load, out.diags);
        if (program.modules.empty()) continue;
        if (files.parse_only) {
            out.parsed.push_back(std::move(program));
            continue;
        }
        const std::size_t errors = out.diags.error_count();
        out.programs.push_back(check::check_program(std::move(program), *out.sources, {.warn_unused = files.warn_unused}, out.diags));
        if (out.diags.error_count() == errors) fold_constants(out.programs.back(), *out.sources, out.diags);
    }
    return out;
}

std::vector<Problem> problems(const Diagnostics& diags, const SourceSet& sources, std::size_t* unlisted) {
    std::vector<Diagnostic> all = diags.sorted(sources);
    if (unlisted) *unlisted = all.size() > Diagnostics::max_reported ? all.size() - Diagnostics::max_reported : 0;
    if (all.size() > Diagnostics::max_reported) all.resize(Diagnostics::max_reported);
    std::vector<Problem> out;
    for (const Diagnostic& d : all) out.push_back(to_problem(d, sources));
    return out;
}

Problem compile_problem(const std::string& file, const std::string& message) {
    return Problem{Severity::error, "", Place{file}, message, "", {}, fmt::format("{}: error: {}\n", file, message)};
}

Problem case_base_problem(const std::string& source, const std::string& text, const SourceSet* sources, std::optional<Range> named_at) {
    log_emitted_code("E0920");
    // The knowledge module writes `SOURCE:LINE:COL: message` (a cell) or `SOURCE: message`.
    Place at{source};
    std::string message = text;
    if (text.starts_with(source + ": ")) {
        message = text.substr(source.size() + 2);
    } else if (text.starts_with(source + ":")) {
        std::size_t i = source.size() + 1;
        auto number = [&](std::uint32_t& out) {
            const std::size_t from = i;
            std::uint64_t n = 0;
            while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && n < 1u << 30) n = n * 10 + static_cast<unsigned>(text[i++] - '0');
            out = static_cast<std::uint32_t>(n);
            return i > from && i < text.size() && text[i] == ':';
        };
        if (number(at.line) && (++i, number(at.column)) && text.compare(i, 2, ": ") == 0) message = text.substr(i + 2);
        else at.line = at.column = 0;
    }
    if (at.line == 0 && sources != nullptr && named_at)
        return to_problem(Diagnostic{"E0920", Severity::error, *named_at, {}, fmt::format("{}: {}", source, message), {}, {}}, *sources);
    const std::string where = at.line ? fmt::format("{}:{}:{}", source, at.line, at.column) : source;
    at.end_line = at.line;
    at.end_column = at.column;
    return Problem{Severity::error, "E0920", at, message, "", {}, fmt::format("{}: error[E0920]: {}\n", where, message)};
}

Problem knowledge_problem(const governor::Governor& governor, const SourceSet& sources) {
    const governor::KnowledgeDesc& k = governor.program().knowledge;
    const bool named_by_policy = governor.case_file() == k.source;
    return case_base_problem(governor.case_file(), governor.knowledge_error().value_or(""), &sources,
                             named_by_policy ? k.source_range : std::nullopt);
}

Problem plain_problem(const std::string& text) { return Problem{Severity::error, "", {}, text, "", {}, text + "\n"}; }

Result<std::string> graph_text(const check::CheckedProgram& program, const SourceSet& sources) {
    auto g = compiler::compile_governor(program, sources);
    if (!g) return g.error();
    return compiler::dump_graph(g.value(), sources);
}

CompileCheck compile_check(const Checked& checked) {
    CompileCheck out;
    std::set<std::string> loaded_bases;
    for (const check::CheckedProgram& program : checked.programs) {
        if (program.program.modules.empty()) continue;
        const std::string root = checked.sources->file(program.program.modules[0].file).path();
        for (const check::Symbol& s : program.symbols) {
            if (s.kind != check::SymbolKind::governor) continue;
            auto compiled = compiler::compile_governor(program, *checked.sources, s.name);
            if (!compiled) {
                out.problems.push_back(compile_problem(root, compiled.error().message));
                continue;
            }
            // Its case base is part of the policy: a cell that `run` would refuse, or that no
            // query could ever match, is found by `check`.
            if (!compiled.value().has_knowledge) continue;
            const governor::KnowledgeDesc& k = compiled.value().knowledge;
            if (!loaded_bases.insert(k.source).second) continue;
            auto loaded = kb::load_case_base(k.source, k.schema);
            if (!loaded) {
                out.problems.push_back(case_base_problem(k.source, loaded.error().message, checked.sources.get(), k.source_range));
                continue;
            }
            out.case_bases.push_back({k.source, loaded.value().cases.size()});
        }
    }
    return out;
}

std::unique_ptr<governor::Governor> build_governor(governor::Program program, const SourceSet& sources,
                                                           const GovernorOptions& options) {
    return std::make_unique<governor::Governor>(std::move(program), options.case_base, options.method, &sources);
}

}  // namespace ethos::pipeline
