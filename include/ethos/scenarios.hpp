// Scenario files: worlds, scenarios, catalogues and tables compiled with their policy, for
// facilities and researchers who run, tabulate and analyse characters (docs/api.md).
//
//   Scenarios  immutable, like Policy: a scenario file with its worlds and the Policy its
//              scenarios name (or the one given instead). Share it between threads.
//   Runner     one thread's context for scenario runs: the interpreter's and governor's state.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ethos/ethos.hpp"
#include "ethos/project.hpp"

namespace ethos {

namespace detail {
struct ScenariosData;
struct RunnerData;
}  // namespace detail

struct ScenarioOptions {
    std::optional<std::filesystem::path> policy;      // replaces every scenario's `policy "…"`
    std::optional<std::filesystem::path> case_base;   // replaces the policy's case file
    std::optional<std::filesystem::path> stdlib;      // replaces the built-in standard library
    std::vector<std::filesystem::path> import_path;   // searched for imports and policies not beside their file
    // A file that declares no scenario and no table (a world, a catalogue) loads without a
    // governor; has_governor() tells.
    bool allow_idle = false;
};

class Scenarios {
public:
    static Loaded<Scenarios> load(const std::filesystem::path& file, const ScenarioOptions& options = {});

    bool has_governor() const;
    const Policy& policy() const;                     // only with has_governor()
    std::vector<std::string> scenarios() const;       // declared in the file itself, in order
    std::vector<std::string> tables() const;

private:
    friend struct detail::Access;
    explicit Scenarios(std::shared_ptr<const detail::ScenariosData> data);
    std::shared_ptr<const detail::ScenariosData> data_;
};

// Where a scenario named on the command line (`ethos run case1`, `ethos run scenarios/case1.scenario`)
// is looked for, as imports are (docs/facility.md, "Running a case by name").
struct ScenarioSearch {
    std::filesystem::path current;                   // the current folder
    std::optional<Project> project;                  // the project worked in, if any: its files, then its import path
    std::optional<std::filesystem::path> shipped;    // the shipped data (share/ethos), itself a project
};

struct FoundScenario {
    std::filesystem::path file;   // the file to load: as given when it is in the current folder
    std::string scenario;         // the scenario to run in it; empty: as --scenario says, or the file's only one
};

// A path (it holds a `/` or ends in `.scenario`, or names a file of the current folder) is looked
// for in the current folder, the project's root, each folder of its import path, then the shipped
// data: the first that is a file. A name is a scenario's declared name, looked for in the project
// (the files of its `table` and `scenarios` that declare it; else the scenarios its table imports,
// which then run as the table runs them, with its policy), then in each folder of its import path,
// then in the shipped data the same way: the first place where one file has it. A name that two
// files of one place declare is ambiguous (E0915); one found nowhere is E0914, a path found
// nowhere E0916, each with a did-you-mean and the places searched.
Loaded<FoundScenario> find_scenario(const std::string& what, const ScenarioSearch& search);

class Runner {
public:
    explicit Runner(const Scenarios& scenarios);      // needs has_governor()
    ~Runner();
    Runner(Runner&&) noexcept;
    Runner& operator=(Runner&&) noexcept;

    // Runs a scenario (with its own character, or `character`) and gives its timeline as the
    // paper's Figure 3 in text: per step what each agent did and what the governor recommended.
    Result<std::string> timeline(std::string_view scenario, std::optional<std::string_view> character = std::nullopt);

private:
    friend struct detail::Access;
    std::unique_ptr<detail::RunnerData> data_;
};

}  // namespace ethos
