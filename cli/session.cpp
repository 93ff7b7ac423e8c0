#include "cli/session.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cli/report.hpp"
#include "engine/graph/compiler.hpp"

namespace ethos::cli {

std::unique_ptr<Session> open_session(const Common& common, const SessionOptions& o, int& exit) {
    exit = bad_input;
    auto s = std::make_unique<Session>();
    Diagnostics diags;
    check::LoadOptions load{common.stdlib_dir};
    if (!o.policy.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(o.policy, ec)) {
            fmt::print(stderr, "--policy {}: error: no such file\n", o.policy);
            return nullptr;
        }
        load.policy_override = o.policy;
    }
    check::Program program = check::load_program(s->sources, o.file, load, diags);
    if (program.modules.empty() || diags.has_errors()) {
        report(common, diags, s->sources);
        return nullptr;
    }
    check::CheckedProgram checked = check::check_program(std::move(program), s->sources, {.warn_unused = false}, diags);
    if (diags.has_errors()) {
        report(common, diags, s->sources);
        return nullptr;
    }
    if (o.skip_if_idle && std::none_of(checked.symbols.begin(), checked.symbols.end(), [](const check::Symbol& x) {
            return x.module == 0 && (x.kind == check::SymbolKind::scenario || x.kind == check::SymbolKind::table);
        })) {
        exit = ok;
        return s;
    }
    auto compiled = graph::compile_run(checked, s->sources);
    if (!compiled) {
        fmt::print(stderr, "{}: error: {}\n", o.file, compiled.error().message);
        return nullptr;
    }
    s->run = std::move(compiled).value();
    s->governor = std::make_unique<governor::Governor>(std::move(s->run.governor), o.kb.empty() ? std::nullopt : std::optional(o.kb),
                                                       kb::Method::kd_tree, &s->sources);
    if (s->governor->knowledge_error()) {
        // Here a facility tries its files, so a case base that cannot be used is bad input. (A
        // governor embedded in a robot survives it, deciding from the rules alone.)
        fmt::print(stderr, "{}\n", *s->governor->knowledge_error());
        return nullptr;
    }
    exit = ok;
    return s;
}

bool write_file(const std::string& path, const std::string& text, const char* flag) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
        fmt::print(stderr, "{} {}: error: cannot write the file\n", flag, path);
        return false;
    }
    return true;
}

std::vector<std::uint32_t> root_scenarios(const Session& s) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < s.run.scenarios.size(); ++i)
        if (s.run.scenarios[i].range.file == 0) out.push_back(i);
    return out;
}

}  // namespace ethos::cli
