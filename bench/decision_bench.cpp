// One governor decision, side by side in one run (Google Benchmark): ethos deciding through its
// public API, as a robot stack embeds it, and the hand-specialised C++ baseline of the same
// semantics (bench/baseline/, checked against the reference traces by tests/baseline_test.cpp).
// Both replay every governor call of the paper's 24 reference runs, one call per iteration; the
// summary at the end gives the medians per decision and their ratio, and the heap allocations
// per decision in steady state (the counter `allocs`, from bench/support/counting_allocator,
// around the timed loop alone). Also: loading the
// standard library, the policy and its case base, and the 24 runs of Table 1.
//
//   build/bench/decision_bench [--benchmark_repetitions=N] [--benchmark_format=json] ...
//   build/bench/decision_bench --instructions=ethos|baseline [ROUNDS]   (for tools/bench-instructions)
//   build/bench/decision_bench --allocations [ROUNDS]   (exit 1 when a decision allocates; ctest)
//
// docs/performance.md says how to read it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/baseline/medication.hpp"
#include "bench/support/counting_allocator.hpp"
#include "bench/support/table1.hpp"
#include "ethos/ethos.hpp"
#include "ethos/json.hpp"
#include "tests/support/reference.hpp"
#include "tests/support/reference_trace.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path root = ETHOS_SOURCE_DIR;
const fs::path traces = ethos::test::medication_traces();   // $ETHOS_REFERENCE, or ../shared/reference

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<json> trace_calls() {   // {trace, decision} of every governor call, in run order
    std::vector<json> out;
    for (int n = 1; n <= 24; ++n) {
        const json trace = json::parse(read(traces / ("case" + std::to_string(n) + ".json")));
        for (const json& d : trace["decisions"]) out.push_back({{"trace", trace}, {"decision", d}});
    }
    return out;
}

// What both sides decide: loaded once, before any timing.
struct Workload {
    std::optional<ethos::Policy> policy;
    std::optional<ethos::Decider> decider;
    std::vector<ethos::Request> requests;
    std::optional<ethos::baseline::Medication> baseline;
    std::vector<ethos::baseline::Request> baseline_requests;
    ethos::baseline::Decision baseline_decision;
    std::size_t candidates = 0;
    std::string error;

    Workload() {
        if (!fs::exists(traces)) {
            error = "the reference's traces are not in " + traces.string() + " (set ETHOS_REFERENCE): nothing to replay";
            return;
        }
        ethos::LoadOptions options;
        options.retrieval = ethos::Retrieval::kd_tree;
        options.case_base = ethos::test::medication_case_base();
        ethos::Loaded<ethos::Policy> loaded = ethos::Policy::load(ethos::test::reference_policy_file(), options);
        if (!loaded) {
            error = loaded.text();
            return;
        }
        policy.emplace(std::move(*loaded.value));
        decider.emplace(*policy);
        for (const json& call : trace_calls()) {
            requests.push_back(ethos::read_request(*policy, ethos::test::request_of(call["trace"], call["decision"])).value());
            baseline_requests.push_back(ethos::baseline::request_of(call["trace"], call["decision"]));
            candidates += requests.back().candidates.size();
        }
        baseline = ethos::baseline::Medication::load(ethos::test::medication_case_base(), error);
        // One pass each: the caches a steady state has (trees, distributions, memos) are built.
        for (std::size_t i = 0; i < requests.size(); ++i) {
            decide_ethos(i);
            decide_baseline(i);
        }
    }

    std::uint32_t decide_ethos(std::size_t i) {
        const ethos::Request& r = requests[i];
        if (!decider->decide(r.blackboard, r.candidates, r.character)) std::abort();
        return static_cast<std::uint32_t>(decider->decision().executed());
    }
    std::uint32_t decide_baseline(std::size_t i) {
        const ethos::baseline::Request& r = baseline_requests[i];
        baseline->decide(r.blackboard, r.candidates, r.character, baseline_decision);
        return baseline_decision.executed;
    }
};

Workload& workload() {
    static Workload w;   // built on first use, after main has parsed the flags
    return w;
}

template <bool Ethos>
void decision(benchmark::State& state) {
    Workload& w = workload();
    if (!w.error.empty()) {
        state.SkipWithError(w.error.c_str());
        return;
    }
    std::size_t i = 0;
    const std::uint64_t before = ethos::bench::allocations();
    for (auto _ : state) {
        benchmark::DoNotOptimize(Ethos ? w.decide_ethos(i) : w.decide_baseline(i));
        if (++i == w.requests.size()) i = 0;
    }
    // Counted around the loop alone: the framework's own allocations are not the decision's.
    state.counters["allocs"] = benchmark::Counter(static_cast<double>(ethos::bench::allocations() - before), benchmark::Counter::kAvgIterations);
    state.counters["candidates"] = static_cast<double>(w.candidates) / static_cast<double>(w.requests.size());
}

void ethos_decision(benchmark::State& s) { decision<true>(s); }
void baseline_decision(benchmark::State& s) { decision<false>(s); }

// Loading the standard library, the reference policy and its case base: what a robot stack
// pays once at start-up (and at each reload).
void ethos_load(benchmark::State& state) {
    for (auto _ : state) {
        ethos::LoadOptions options;
        options.case_base = ethos::test::medication_case_base();
        ethos::Loaded<ethos::Policy> p = ethos::Policy::load(ethos::test::reference_policy_file(), options);
        if (!p) state.SkipWithError("the reference policy does not load");
        benchmark::DoNotOptimize(p.value);
    }
}

// The paper's experiment: the 24 runs of Table 1 (6 scenarios × 4 characters, 29 steps each)
// with the shipped facility policy, compiled once.
void ethos_table1_runs(benchmark::State& state) {
    ethos::bench::Table1 table(ETHOS_SOURCE_DIR);
    if (table.setups.empty()) {
        state.SkipWithError("the shipped Table 1 does not load");
        return;
    }
    std::size_t decisions = 0;
    for (auto _ : state) decisions = table.run();
    state.counters["runs"] = static_cast<double>(table.setups.size());
    state.counters["decisions"] = static_cast<double>(decisions);
}

BENCHMARK(ethos_decision);
BENCHMARK(baseline_decision);
BENCHMARK(ethos_load)->Unit(benchmark::kMillisecond);
BENCHMARK(ethos_table1_runs)->Unit(benchmark::kMillisecond);

// Prints what Google Benchmark prints, and then the comparison the bench is for.
class Summary final : public benchmark::ConsoleReporter {
public:
    Summary() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_Defaults : OO_Tabular) {}   // colours on a terminal only
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            const std::string name = r.run_name.function_name;
            const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
            if (median || single) time_[name] = r.GetAdjustedRealTime();   // in the benchmark's unit
            if (auto a = r.counters.find("allocs"); a != r.counters.end() && (median || single)) allocations_[name] = a->second;
        }
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        if (!time_.count("ethos_decision") || !time_.count("baseline_decision")) return;
        const double e = time_["ethos_decision"], b = time_["baseline_decision"];
        std::printf("\none decision (median of the repetitions, ns): ethos %.0f, baseline %.0f, ratio %.2f\n", e, b, e / b);
        if (!ethos::bench::counting_allocations()) {
            std::printf("heap allocations: not counted in a sanitizer build\n");
            return;
        }
        std::printf("heap allocations per decision in steady state: ethos %.2f, baseline %.2f\n", allocations_["ethos_decision"],
                    allocations_["baseline_decision"]);
    }

private:
    std::map<std::string, double> time_, allocations_;
};

// Runs ROUNDS passes over every call through one side alone, for callgrind
// (tools/bench-instructions counts the instructions of `replay` only).
[[gnu::noinline]] std::uint64_t replay(Workload& w, bool ethos, int rounds) {
    std::uint64_t checksum = 0;
    for (int r = 0; r < rounds; ++r)
        for (std::size_t i = 0; i < w.requests.size(); ++i) checksum += ethos ? w.decide_ethos(i) : w.decide_baseline(i);
    return checksum;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 2 && std::strncmp(argv[1], "--instructions=", 15) == 0) {
        const std::string side = argv[1] + 15;
        const int rounds = argc >= 3 ? std::max(1, std::atoi(argv[2])) : 10;
        Workload& w = workload();
        if (!w.error.empty() || (side != "ethos" && side != "baseline")) {
            std::fprintf(stderr, "decision_bench: %s\n", w.error.empty() ? "--instructions=ethos or --instructions=baseline" : w.error.c_str());
            return 2;
        }
        const std::uint64_t checksum = replay(w, side == "ethos", rounds);
        std::printf("%s: %d rounds of %zu decisions, checksum %llu\n", side.c_str(), rounds, w.requests.size(),
                    static_cast<unsigned long long>(checksum));
        return 0;
    }
    if (argc >= 2 && std::strcmp(argv[1], "--allocations") == 0) {
        // Not a timing: a count, the same on every run, so ctest may hold it at 0.
        const int rounds = argc >= 3 ? std::max(1, std::atoi(argv[2])) : 3;
        if (!ethos::bench::counting_allocations()) {
            std::printf("decision_bench: allocations are not counted under a sanitizer: skipped\n");
            return 77;
        }
        Workload& w = workload();
        if (!w.error.empty()) {
            std::printf("decision_bench: %s: skipped\n", w.error.c_str());
            return 77;
        }
        const std::uint64_t before = ethos::bench::allocations();
        (void)replay(w, true, rounds);
        const std::uint64_t made = ethos::bench::allocations() - before;
        std::printf("ethos: %llu heap allocations in %d rounds of %zu decisions, in steady state\n",
                    static_cast<unsigned long long>(made), rounds, w.requests.size());
        return made == 0 ? 0 : 1;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    Summary summary;
    benchmark::RunSpecifiedBenchmarks(&summary);
    benchmark::Shutdown();
    return 0;
}
