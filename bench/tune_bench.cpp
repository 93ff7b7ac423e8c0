// How long the exact analysis of character space takes: the explorer over the whole space for
// each scenario of the shipped Table 1 (what `ethos tune`, `sweep` and `lint` start from), with
// the scenario runs and cells it needed. Prints medians over the rounds.
//
//   build/bench/tune_bench [rounds]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "api/access.hpp"
#include "engine/analysis/explorer.hpp"
#include "ethos/scenarios.hpp"

int main(int argc, char** argv) {
    using namespace ethos;
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
    const Loaded<Scenarios> loaded = Scenarios::load(std::string(ETHOS_SOURCE_DIR) + "/scenarios/table1.scenario");
    if (!loaded || detail::Access::data(*loaded.value)->run.tables.empty()) {
        std::printf("tune_bench: the shipped Table 1 does not load\n%s", loaded.text().c_str());
        return 2;
    }
    Runner runner(*loaded.value);
    governor::Workspace& gov = detail::Access::data(runner).workspace;
    scenario::Interpreter& interpreter = detail::Access::data(runner).interpreter;
    const scenario::RunProgram& run = detail::Access::data(*loaded.value)->run;
    const scenario::TableDesc& t = run.tables[0];
    std::vector<double> times;
    std::size_t runs = 0, cells = 0, leaves = 0;
    for (int r = 0; r < rounds; ++r) {
        analysis::Explorer explorer(run, gov, interpreter);   // a fresh one: no constraints kept
        runs = cells = leaves = 0;
        const auto start = std::chrono::steady_clock::now();
        for (std::uint32_t s : t.scenarios) {
            auto ex = explorer.explore(s, analysis::whole_space(gov.program().traits));
            if (!ex) {
                std::printf("tune_bench: %s\n", ex.error().message.c_str());
                return 2;
            }
            runs += ex->runs;
            cells += ex->cells;
            leaves += ex->leaves.size();
        }
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(times.begin(), times.end());
    std::printf("tune_bench: %zu scenarios over the whole character space, %d rounds\n", t.scenarios.size(), rounds);
    std::printf("  %zu scenario runs, %zu cells rated, %zu leaves\n", runs, cells, leaves);
    std::printf("  all scenarios: median %.2f ms (min %.2f, max %.2f)\n", times[times.size() / 2], times.front(), times.back());
    return 0;
}
