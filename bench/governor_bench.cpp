// How long one governor decision takes: every governor call of the 24 reference runs, replayed
// through tests/reference/reference.policy with the reference case base, many times, through the public
// API as a robot stack embeds it (one Decider; explanations are rendered on request, so not here).
// With THREADS > 1, that many threads decide at once, each with its own Decider on the one shared
// Policy: on a quiet machine with as many cores, the median should not move (no contention). Prints the median
// and the spread of the per-decision time over the rounds, for both nearest-neighbour methods.
//
//   build/bench/governor_bench [rounds] [threads]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ethos/ethos.hpp"
#include "tests/support/reference.hpp"
#include "ethos/json.hpp"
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
    const int threads = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
    const auto traces = test::medication_traces();   // $ETHOS_REFERENCE, or ../shared/reference
    if (!std::filesystem::exists(traces)) {
        std::printf("governor_bench: the reference's traces are not in %s (set ETHOS_REFERENCE); nothing to measure\n", traces.c_str());
        return 77;
    }
    for (Retrieval method : {Retrieval::brute_force, Retrieval::kd_tree}) {
        LoadOptions options;
        options.retrieval = method;
        options.case_base = test::medication_case_base();
        const Loaded<Policy> policy = Policy::load(test::reference_policy_file(), options);
        if (!policy) {
            std::fputs(policy.text().c_str(), stderr);
            return 2;
        }
        std::vector<Request> requests;
        for (int n = 1; n <= 24; ++n) {
            const json trace = json::parse(read(traces / ("case" + std::to_string(n) + ".json")));
            for (const json& d : trace["decisions"]) requests.push_back(read_request(*policy.value, test::request_of(trace, d)).value());
        }
        std::size_t candidates = 0;
        for (const auto& r : requests) candidates += r.candidates.size();
        // Each thread: its own Decider, every request once per round; the per-decision time of
        // every thread's every round is one sample.
        std::vector<std::vector<double>> samples(static_cast<std::size_t>(threads));
        std::vector<int> checksums(static_cast<std::size_t>(threads), 0);
        auto work = [&](std::size_t t) {
            Decider decider(*policy.value);
            for (int round = 0; round < rounds; ++round) {
                const auto start = std::chrono::steady_clock::now();
                for (const auto& r : requests) {
                    if (!decider.decide(r.blackboard, r.candidates, r.character)) std::abort();
                    checksums[t] += static_cast<int>(decider.decision().executed());
                }
                const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
                samples[t].push_back(took.count() / static_cast<double>(requests.size()));
            }
        };
        std::vector<std::thread> pool;
        for (std::size_t t = 1; t < samples.size(); ++t) pool.emplace_back(work, t);
        work(0);
        for (std::thread& th : pool) th.join();
        std::vector<double> per_decision;
        for (const auto& s : samples) per_decision.insert(per_decision.end(), s.begin(), s.end());
        const int executed = checksums[0];
        for (int c : checksums)
            if (c != executed) return 3;   // the threads must all decide alike
        std::sort(per_decision.begin(), per_decision.end());
        std::printf("%-11s %zu decisions (%zu candidates) x %d rounds x %d threads: median %.2f us per decision (%.2f us per candidate), "
                    "fastest round %.2f, slowest %.2f  [checksum %d]\n",
                    method == Retrieval::kd_tree ? "kd-tree" : "brute-force", requests.size(), candidates, rounds, threads,
                    per_decision[per_decision.size() / 2],
                    per_decision[per_decision.size() / 2] * static_cast<double>(requests.size()) / static_cast<double>(candidates),
                    per_decision.front(), per_decision.back(), executed);
    }
    return 0;
}
