// `ethos decide POLICY --input BLACKBOARD.json`: one governor decision, explained.

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "ethos/ethos.hpp"
#include "ethos/json.hpp"
#include "grammar/read_file.hpp"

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
    // A blackboard is a few hundred bytes; the bound keeps `--input /dev/zero` from reading forever,
    // and a pipe is read only when asked for by name (`--input -`), so a FIFO cannot block it.
    constexpr std::size_t max_input_bytes = 4u << 20;
    const auto read = o.input == "-" ? read_stdin(max_input_bytes) : read_file(o.input, max_input_bytes);
    if (!read) {
        report_error(common, code::request, o.input == "-" ? "<stdin>" : o.input, fmt::format("cannot read the blackboard: {}", read.error().message));
        return bad_input;
    }
    const std::string& text = read.value();
    const auto request = parse_request(*policy.value, text, o.character);
    if (!request) {
        report_error(common, code::request, o.input, request.error().message);
        return bad_input;
    }
    Decider decider(*policy.value);
    if (!o.seed.empty())
        if (Status seeded = decider.set_seed(o.seed); !seeded) {
            report_error(common, code::bad_value, "--seed " + o.seed, seeded.error().message);
            return bad_input;
        }
    if (Status done = decider.decide(request->blackboard, request->candidates, request->character); !done) {
        report_error(common, code::request, o.input, done.error().message);
        return bad_input;
    }
    if (o.format == "json")
        fmt::print("{}\n", to_json(decider.decision()).dump(2));
    else
        fmt::print("{}", decider.decision().text());
    return ok;
}

}  // namespace ethos::cli
