// `ethos decide POLICY --input BLACKBOARD.json`: one governor decision, explained.
#include <filesystem>
#include <fstream>

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "ethos/ethos.hpp"
#include "ethos/json.hpp"

namespace ethos::cli {

int run_decide(const Common& common, const DecideOptions& o) {
    LoadOptions options;
    if (!o.governor.empty()) options.governor = o.governor;
    if (!o.kb.empty()) options.case_base = o.kb;
    options.stdlib = common.stdlib_dir;
    options.import_path = common.import_path;
    // Here a facility tries its files, so a case base that cannot be used is bad input. (A
    // governor embedded in a robot may survive it, deciding from the rules alone.)
    options.require_knowledge = true;
    const Loaded<Policy> policy = Policy::load(o.policy, options);
    report(common, policy);
    if (!policy) return bad_input;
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
    const auto request = parse_request(*policy.value, text, o.character);
    if (!request) {
        fmt::print(stderr, "{}: error: {}\n", o.input, request.error().message);
        return bad_input;
    }
    Decider decider(*policy.value);
    if (Status done = decider.decide(request->blackboard, request->candidates, request->character); !done) {
        fmt::print(stderr, "{}: error: {}\n", o.input, done.error().message);
        return bad_input;
    }
    if (o.format == "json")
        fmt::print("{}\n", to_json(decider.decision()).dump(2));
    else
        fmt::print("{}", decider.decision().text());
    return ok;
}

}  // namespace ethos::cli
