// A project: a folder with an `ethos.toml` at its root that names its policy, scenarios, table,
// golden files and import search path (docs/projects.md). The CLI's `table`, `test`, `tune`,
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

#include "ethos/result.hpp"

namespace ethos {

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

    // The ethos.toml in `start` or its nearest ancestor that has one, or none.
    static std::optional<std::filesystem::path> locate(const std::filesystem::path& start);

    // Whether `path` lies inside the project's root (after normalisation; not through `..`).
    bool contains(const std::filesystem::path& path) const;
};

}  // namespace ethos
