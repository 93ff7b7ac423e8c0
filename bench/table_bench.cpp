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

#include "bench/support/table1.hpp"

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
    ethos::bench::Table1 table(ETHOS_SOURCE_DIR);
    if (table.setups.empty()) {
        std::printf("table_bench: the shipped Table 1 does not load\n%s", table.loaded.text().c_str());
        return 2;
    }
    std::vector<double> times;
    std::size_t decisions = 0;
    for (int r = 0; r < rounds; ++r) {
        const auto start = std::chrono::steady_clock::now();
        decisions = table.run();
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(times.begin(), times.end());
    const double median = times[times.size() / 2];
    const auto runs = static_cast<double>(table.setups.size());
    std::printf("table_bench: %zu runs, %zu decisions per table, %d rounds\n", table.setups.size(), decisions, rounds);
    std::printf("  whole table: median %.3f ms (min %.3f, max %.3f)\n", median, times.front(), times.back());
    std::printf("  per run:     median %.1f us; per decision %.2f us\n", median * 1000 / runs,
                median * 1000 / static_cast<double>(decisions));
    return 0;
}
