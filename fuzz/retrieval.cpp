// Fuzz target (differential): the knowledge base's two ways of finding the nearest cases, the
// kd-tree and brute force, must give the same decision — the same neighbours, distances, weights,
// opinion, outcome and explanation — for every request. The facility policy is loaded once with
// each; a request is built from the bytes as fuzz/decide.cpp builds its structured ones, decided
// by both, and the two decisions' JSON must be byte-identical.
#include <cstddef>
#include <cstdint>

#include "common.hpp"
#include "ethos/json.hpp"
#include "requests.hpp"

namespace {

using namespace ethos;

struct Both {
    Policy kd_tree, brute_force;
    Decider by_tree, by_force;

    Both(Policy a, Policy b) : kd_tree(std::move(a)), brute_force(std::move(b)), by_tree(kd_tree), by_force(brute_force) {}
};

Both& both() {
    static Both b = [] {
        const auto file = fuzz::source_dir() / "policies" / "facility.policy";
        LoadOptions brute;
        brute.retrieval = Retrieval::brute_force;
        return Both(fuzz::load_policy(file), fuzz::load_policy(file, brute));
    }();
    return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Both& b = both();
    FuzzedDataProvider in(data, size);
    const nlohmann::json request = fuzz::structured_request(in, detail::Access::data(b.kd_tree)->program());
    auto for_tree = read_request(b.kd_tree, request);
    auto for_force = read_request(b.brute_force, request);
    if (for_tree.ok() != for_force.ok()) fuzz::finding("the two policies disagree on whether a request is valid", request.dump());
    if (!for_tree) return 0;
    const Status tree = b.by_tree.decide(for_tree->blackboard, for_tree->candidates, for_tree->character);
    const Status force = b.by_force.decide(for_force->blackboard, for_force->candidates, for_force->character);
    if (tree.ok() != force.ok()) fuzz::finding("one retrieval decided and the other did not", request.dump());
    if (!tree) return 0;
    const std::string a = to_json(b.by_tree.decision()).dump(), c = to_json(b.by_force.decision()).dump();
    if (a != c) fuzz::finding("the kd-tree and brute force give different decisions", request.dump() + "\n" + a + "\n" + c);
    return 0;
}
