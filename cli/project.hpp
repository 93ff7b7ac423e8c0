// The project a command works on (docs/projects.md): the one whose ethos.toml is in the current
// directory or above it, else the shipped example installed beside the binary (share/ethos).
// Its files are the defaults of a missing FILE, PATH or --golden-dir; its import path, then the
// shipped share/ethos, is searched for imports that are not beside their file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "cli/commands.hpp"
#include "ethos/project.hpp"

namespace ethos::cli {

struct Projects {
    std::optional<Project> here;       // the project that contains the current directory
    std::optional<Project> shipped;    // share/ethos beside the binary, when installed, outside any project
    std::filesystem::path shipped_dir; // where the shipped example is looked for (share/ethos)

    const Project* active() const { return here ? &*here : shipped ? &*shipped : nullptr; }
    // The import search path: the project's own, then the shipped share/ethos.
    std::vector<std::filesystem::path> import_path() const;
};

// Where the CLI looks for the shipped data: share/ethos beside the binary (installed:
// ../share/ethos; the build tree: share/ethos), then as the library does (ETHOS_DATA_DIR, then
// XDG_DATA_DIRS: ethos/project.hpp).
DataSearch data_search();
// The shipped data found so; when it is found nowhere, ../share/ethos beside the binary, which
// does not exist.
std::filesystem::path shipped_data_dir();

// `ethos --data-dir` and `ethos --doc-dir`: the folder of the shipped data, or of the installed
// documentation (share/doc/ethos beside it), alone on a line; an error (E0807, E0808, E0904) when
// there is none.
enum class Where { data, docs };
int run_where(const Common& common, Where what);

// Finds both; on a project file with errors prints them and gives none (`exit` says why).
std::optional<Projects> find_projects(const Common& common, int& exit);

// What a command uses when it is given no FILE (`table`) or POLICY (`policy`): the active
// project's, shown relative to the current directory. Without one, says so on stderr.
std::optional<std::string> default_file(const Common& common, const Projects& projects, const char* command, const char* key);

// `check`'s default: the active project's policy, table and scenario files.
bool check_defaults(const Common& common, const Projects& projects, std::vector<std::string>& files);

// `fmt`'s default: every .policy and .scenario file of the project that contains the current
// directory (folders starting with `.` and the `golden` folder left out), sorted. Never the
// shipped example's.
bool fmt_defaults(const Common& common, const Projects& projects, std::vector<std::string>& files);

// The scenario files of files and folders (a folder's *.scenario files, sorted, at any depth).
// A path that is neither is said on stderr and sets `bad`.
// The files of `dir` with `extension` (".scenario"), at any depth, sorted.
std::vector<std::string> files_under(const std::string& dir, std::string_view extension);
std::vector<std::string> scenario_files(const Common& common, const std::vector<std::string>& paths, bool& bad);

// `test`'s defaults: the active project's `scenarios` and `golden`. `--update` never rewrites the
// shipped example's golden files. Says what is missing on stderr and gives false.
bool test_defaults(const Common& common, const Projects& projects, TestOptions& options);

// A path as a person reads it: relative to the current directory when it lies inside it.
std::string shown(const std::filesystem::path& path);

}  // namespace ethos::cli
