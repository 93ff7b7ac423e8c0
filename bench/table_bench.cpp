// How long the paper's experiment takes: the 24 runs of Table 1 (6 scenarios × 4 characters, 29
// steps each) with the shipped facility policy and case base, compiled once and run many times.
// Prints the median and the spread of one whole table over the rounds, and per run.
//
//   build/bench/table_bench [rounds]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "api/access.hpp"
#include "ethos/scenarios.hpp"

int main(int argc, char** argv) {
    using namespace ethos;
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
    const Loaded<Scenarios> loaded = Scenarios::load(std::string(ETHOS_SOURCE_DIR) + "/scenarios/table1.scenario");
    if (!loaded || detail::Access::data(*loaded.value)->run.tables.empty()) {
        std::printf("table_bench: the shipped Table 1 does not load\n%s", loaded.text().c_str());
        return 2;
    }
    Runner runner(*loaded.value);
    scenario::Interpreter& interpreter = detail::Access::data(runner).interpreter;
    const scenario::TableDesc& t = detail::Access::data(*loaded.value)->run.tables[0];
    std::vector<scenario::Setup> setups;
    for (std::uint32_t s : t.scenarios)
        for (const std::string& c : t.characters) setups.push_back(interpreter.setup(s, c).value());
    std::vector<double> times;
    std::size_t decisions = 0;
    for (int r = 0; r < rounds; ++r) {
        decisions = 0;
        const auto start = std::chrono::steady_clock::now();
        for (const scenario::Setup& s : setups) decisions += interpreter.run(s).decisions.size();
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(times.begin(), times.end());
    const double median = times[times.size() / 2];
    std::printf("table_bench: %zu runs, %zu decisions per table, %d rounds\n", setups.size(), decisions, rounds);
    std::printf("  whole table: median %.3f ms (min %.3f, max %.3f)\n", median, times.front(), times.back());
    std::printf("  per run:     median %.1f us; per decision %.2f us\n", median * 1000 / static_cast<double>(setups.size()),
                median * 1000 / static_cast<double>(decisions));
    return 0;
}
