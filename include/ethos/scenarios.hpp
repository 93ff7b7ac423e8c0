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
