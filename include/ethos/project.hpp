// A project: a folder with an `ethos.toml` at its root that names its policy, scenarios, table,
// golden files and import search path (docs/projects.md); and where ethos's shipped data is. The CLI's `table`, `test`, `tune`,
// `lint` and `sweep` work on the project that contains the current directory when they are given
// no file, and write nothing outside it.
//
//   # ethos.toml
//   name = "st-anne"
//   policy = "policies/facility.policy"
//   scenarios = ["scenarios"]
//   table = "scenarios/table1.scenario"
//   golden = "tests/golden"
//   import_path = ["lib"]
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ethos/ethos.hpp"
#include "ethos/result.hpp"

namespace ethos {

// Where ethos's shipped data is: `share/ethos` of an install (the standard medication domain, the
// paper's policies, case base, scenarios and goldens, the template of `ethos init`). libethos.a is
// static and has no place of its own, so a program that embeds it finds the data at run time, in
// this order, and never has a path of the install compiled in (docs/api.md):
//   1. each folder of `first`, in order (the CLI puts ../share/ethos beside its binary here);
//   2. ETHOS_DATA_DIR when it is set and not empty: that folder, which must then hold the data
//      (E0807 otherwise; the search does not go on past a setting that is wrong);
//   3. `ethos` under each folder of XDG_DATA_DIRS, in order (unset or empty:
//      /usr/local/share:/usr/share, as the XDG Base Directory specification says; a relative
//      entry is not searched, as it says too).
// A folder holds the data when it has the shipped project's ethos.toml and its policies/ folder.
struct DataSearch {
    std::vector<std::filesystem::path> first;
    std::optional<std::string> ethos_data_dir;     // ETHOS_DATA_DIR; none: unset
    std::optional<std::string> xdg_data_dirs;      // XDG_DATA_DIRS; none: unset
    // `first` empty, the two variables read from the process's environment.
    static DataSearch from_environment();
};

// The folder found, absolute and normalised; else E0807 (ETHOS_DATA_DIR names no such folder) or
// E0808 (found nowhere), whose message names every place searched.
Loaded<std::filesystem::path> find_data_dir(const DataSearch& search = DataSearch::from_environment());

struct Project {
    static constexpr const char* file_name = "ethos.toml";

    std::filesystem::path root;                     // the folder that holds ethos.toml, absolute
    std::string name;                               // empty when not given
    // Absolute and normalised; each was checked to exist when the project was loaded.
    std::optional<std::filesystem::path> policy;    // what `check` and `decide` use by default
    std::vector<std::filesystem::path> scenarios;   // files or folders: what `test` runs
    std::optional<std::filesystem::path> table;     // the file declaring the table: `table`, `tune`, `lint`, `sweep`
    std::optional<std::filesystem::path> golden;    // `test`'s golden outputs; inside the project (it may not exist yet)
    std::vector<std::filesystem::path> import_path; // searched after the importing file's folder

    // Reads and checks an ethos.toml. Every problem names file:line:col (E0800–E0804).
    static Loaded<Project> load(const std::filesystem::path& manifest);

    // Writes a new project into `dir` (missing or empty) from a template folder: each of its files,
    // `{{name}}` replaced by `name` (empty: the folder's name), then loads it. Never overwrites a
    // file (E0805). `ethos init` uses the shipped share/ethos/templates/facility.
    static Loaded<Project> create(const std::filesystem::path& dir, const std::filesystem::path& template_dir, std::string name = {});

    // The project's `policy`, loaded as `ethos check` and `ethos decide` load it: an import not
    // beside its file is searched along the project's `import_path`, then in the shipped data
    // (find_data_dir(data)); `options.import_path` is replaced by these. E0809 when the project
    // names no `policy`; E0807 when ETHOS_DATA_DIR is set wrong. When the data is found nowhere,
    // the policy is loaded with the project's import path alone: a policy that needs nothing
    // shipped loads; one that does fails with the E0808 that says why, followed by the imports
    // that could not be read (E0201), and not by what those imports would have declared.
    Loaded<Policy> load_policy(LoadOptions options = {}, const DataSearch& data = DataSearch::from_environment()) const;

    // The ethos.toml in `start` or its nearest ancestor that has one, or none.
    static std::optional<std::filesystem::path> locate(const std::filesystem::path& start);

    // Whether `path` lies inside the project's root (after normalisation; not through `..`).
    bool contains(const std::filesystem::path& path) const;
};

}  // namespace ethos
