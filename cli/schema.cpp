// `ethos schema POLICY`: the JSON Schema of the policy's decision request (docs/serve.md), so that
// a robot stack can validate what it sends before it sends it.
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "ethos/ethos.hpp"
#include "ethos/json.hpp"

namespace ethos::cli {

int run_schema(const Common& common, const SchemaOptions& o) {
    LoadOptions options;
    if (!o.governor.empty()) options.governor = o.governor;
    options.stdlib = common.stdlib_dir;
    options.import_path = common.import_path;
    options.require_knowledge = false;   // the request does not depend on the case base
    const Loaded<Policy> policy = Policy::load(o.policy, options);
    report(common, policy);
    if (!policy) return bad_input;
    fmt::print("{}\n", request_schema(*policy.value).dump(2));
    return ok;
}

}  // namespace ethos::cli
