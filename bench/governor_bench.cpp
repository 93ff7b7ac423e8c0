// How long one governor decision takes: every governor call of the 24 reference runs, replayed
// through policies/reference.policy with the reference case base, many times. Prints the median
// and the spread of the per-decision time over the rounds, for both nearest-neighbour methods.
//
//   build/bench/governor_bench [rounds]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/checker/program.hpp"
#include "engine/governor/governor.hpp"
#include "engine/governor/request.hpp"
#include "engine/graph/compiler.hpp"
#include "tests/support/reference_trace.hpp"

namespace {

using nlohmann::json;

std::string read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

int main(int argc, char** argv) {
    using namespace ethos;
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
    const std::filesystem::path root = ETHOS_SOURCE_DIR;
    const auto traces = root / ".." / "shared" / "reference" / "medication" / "traces";
    if (!std::filesystem::exists(traces)) {
        std::puts("governor_bench: ../shared is not here; nothing to measure");
        return 0;
    }
    SourceSet sources;
    Diagnostics diags;
    auto program = check::load_program(sources, (root / "policies" / "reference.policy").string(), {ETHOS_STDLIB_DIR}, diags);
    auto checked = check::check_program(std::move(program), sources, {.warn_unused = false}, diags);
    auto compiled = graph::compile_governor(checked, sources);
    if (diags.has_errors() || !compiled) return 2;
    for (kb::Method method : {kb::Method::brute_force, kb::Method::kd_tree}) {
        governor::Governor gov(compiled.value(), std::nullopt, method, &sources);
        std::vector<governor::Request> requests;
        for (int n = 1; n <= 24; ++n) {
            const json trace = json::parse(read(traces / ("case" + std::to_string(n) + ".json")));
            for (const json& d : trace["decisions"]) requests.push_back(governor::decode_request(gov.program(), test::request_of(trace, d), "").value());
        }
        std::size_t candidates = 0;
        for (const auto& r : requests) candidates += r.candidates.size();
        std::vector<double> per_decision;
        int executed = 0;
        for (int round = 0; round < rounds; ++round) {
            const auto start = std::chrono::steady_clock::now();
            for (const auto& r : requests) executed += static_cast<int>(gov.decide(r.blackboard, r.candidates, r.traits).executed);
            const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
            per_decision.push_back(took.count() / static_cast<double>(requests.size()));
        }
        std::sort(per_decision.begin(), per_decision.end());
        std::printf("%-11s %zu decisions (%zu candidates) x %d rounds: median %.2f us per decision (%.2f us per candidate), "
                    "fastest round %.2f, slowest %.2f  [checksum %d]\n",
                    method == kb::Method::kd_tree ? "kd-tree" : "brute-force", requests.size(), candidates, rounds,
                    per_decision[per_decision.size() / 2],
                    per_decision[per_decision.size() / 2] * static_cast<double>(requests.size()) / static_cast<double>(candidates),
                    per_decision.front(), per_decision.back(), executed);
    }
    return 0;
}
