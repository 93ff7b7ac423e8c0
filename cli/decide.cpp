// `ethos decide POLICY --input BLACKBOARD.json`: one governor decision, explained.
#include <filesystem>
#include <fstream>

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "engine/checker/program.hpp"
#include "engine/governor/governor.hpp"
#include "engine/governor/request.hpp"
#include "engine/graph/compiler.hpp"
#include "render/decision.hpp"

namespace ethos::cli {

int run_decide(const Common& common, const DecideOptions& o) {
    SourceSet sources;
    Diagnostics diags;
    check::Program program = check::load_program(sources, o.policy, {common.stdlib_dir}, diags);
    if (program.modules.empty() || diags.has_errors()) {
        report(common, diags, sources);
        return bad_input;
    }
    check::CheckedProgram checked = check::check_program(std::move(program), sources, {.warn_unused = false}, diags);
    if (diags.has_errors()) {
        report(common, diags, sources);
        return bad_input;
    }
    auto compiled = graph::compile_governor(checked, sources, o.governor.empty() ? std::nullopt : std::optional(o.governor));
    if (!compiled) {
        fmt::print(stderr, "{}: error: {}\n", o.policy, compiled.error().message);
        return bad_input;
    }
    std::error_code ec;
    if (std::filesystem::is_directory(o.input, ec)) {
        fmt::print(stderr, "{}: error: it is a directory, not a file\n", o.input);
        return bad_input;
    }
    std::ifstream in(o.input, std::ios::binary);
    if (!in) {
        fmt::print(stderr, "{}: error: cannot read the blackboard: no such file\n", o.input);
        return bad_input;
    }
    // A blackboard is a few hundred bytes; the bound keeps `--input /dev/zero` from reading forever.
    constexpr std::size_t max_input_bytes = 4u << 20;
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > max_input_bytes) {
            fmt::print(stderr, "{}: error: cannot read the blackboard: it is longer than the limit of {} bytes (4 MiB)\n", o.input,
                       max_input_bytes);
            return bad_input;
        }
    }
    nlohmann::json json;
    try {  // nlohmann reports the line and column of a syntax error only through its exception
        json = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        fmt::print(stderr, "{}: error: not valid JSON: {}\n", o.input, e.what());
        return bad_input;
    }
    auto request = governor::decode_request(compiled.value(), json, o.character);
    if (!request) {
        fmt::print(stderr, "{}: error: {}\n", o.input, request.error().message);
        return bad_input;
    }
    governor::Governor gov(std::move(compiled).value(), o.kb.empty() ? std::nullopt : std::optional(o.kb), kb::Method::kd_tree,
                           &sources);
    if (gov.knowledge_error()) {
        // Here a facility tries its files, so a case base that cannot be used is bad input. (A
        // governor embedded in a robot survives it, deciding from the rules alone.)
        fmt::print(stderr, "{}\n", *gov.knowledge_error());
        return bad_input;
    }
    const governor::Decision d = gov.decide(request->blackboard, request->candidates, request->traits);
    if (o.format == "json")
        fmt::print("{}\n", render::decision_json(d, gov.program()).dump(2));
    else
        fmt::print("{}", render::decision_text(d, gov.program()));
    return ok;
}

}  // namespace ethos::cli
