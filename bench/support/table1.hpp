// The paper's experiment as the benches run it: the 24 runs of Table 1 (6 scenarios × 4
// characters, 29 steps each) of scenarios/table1.scenario, compiled once, with the interpreter
// that runs them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "api/access.hpp"
#include "ethos/scenarios.hpp"

namespace ethos::bench {

struct Table1 {
    Loaded<Scenarios> loaded;
    std::optional<Runner> runner;
    std::vector<scenario::Setup> setups;

    // Empty `setups` when the shipped table does not load; `loaded.text()` then says why.
    explicit Table1(const std::string& source_dir) : loaded(Scenarios::load(source_dir + "/scenarios/table1.scenario")) {
        if (!loaded || detail::Access::data(*loaded.value)->run.tables.empty()) return;
        runner.emplace(*loaded.value);
        const scenario::TableDesc& t = detail::Access::data(*loaded.value)->run.tables[0];
        for (std::uint32_t s : t.scenarios)
            for (const std::string& c : t.characters) setups.push_back(interpreter().setup(s, c).value());
    }

    scenario::Interpreter& interpreter() { return detail::Access::data(*runner).interpreter; }

    // Runs all 24; the number of governor decisions they made.
    std::size_t run() {
        std::size_t decisions = 0;
        for (const scenario::Setup& s : setups) decisions += interpreter().run(s).decisions.size();
        return decisions;
    }
};

}  // namespace ethos::bench
