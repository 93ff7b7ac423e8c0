#include "cli/project.hpp"

#include <fmt/format.h>
#include <system_error>

#include "cli/report.hpp"

#ifndef ETHOS_DATA_FROM_BIN
#define ETHOS_DATA_FROM_BIN "../share/ethos"
#endif

namespace ethos::cli {
namespace fs = std::filesystem;

namespace {

// share/ethos, found from the binary's own place: an installed tree can move as a whole.
fs::path shipped_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    return (exe.parent_path() / ETHOS_DATA_FROM_BIN).lexically_normal();
}

std::optional<Project> load(const Common& common, const fs::path& manifest, int& exit) {
    Loaded<Project> loaded = Project::load(shown(manifest));
    report(common, loaded);
    if (!loaded) exit = bad_input;
    return std::move(loaded.value);
}

}  // namespace

std::vector<fs::path> Projects::import_path() const {
    std::vector<fs::path> out;
    if (here)
        for (const fs::path& dir : here->import_path) out.push_back(shown(dir));
    std::error_code ec;
    if (!shipped_dir.empty() && fs::is_directory(shipped_dir, ec)) out.push_back(shipped_dir);
    return out;
}

std::optional<Projects> find_projects(const Common& common, int& exit) {
    exit = ok;
    Projects out;
    out.shipped_dir = shipped_dir();
    std::error_code ec;
    if (auto manifest = Project::locate(fs::current_path(ec))) {
        out.here = load(common, *manifest, exit);
        if (!out.here) return std::nullopt;
    }
    // The shipped example's own files are the defaults only outside any project.
    if (!out.here && !out.shipped_dir.empty() && fs::is_regular_file(out.shipped_dir / Project::file_name, ec)) {
        out.shipped = load(common, out.shipped_dir / Project::file_name, exit);
        if (!out.shipped) return std::nullopt;
    }
    return out;
}

namespace {

void no_project(const Projects& projects, const char* command, const char* what) {
    std::error_code ec;
    fmt::print(stderr,
               "ethos {}: error: no {} given, and no project here: there is no {} in {} or a folder above it, "
               "and no shipped example at {}\n"
               "help: give the {}, or run in a project (docs/projects.md)\n",
               command, what, Project::file_name, fs::current_path(ec).string(), projects.shipped_dir.string(), what);
}

}  // namespace

std::optional<std::string> default_file(const Projects& projects, const char* command, const char* key) {
    const Project* p = projects.active();
    if (!p) {
        no_project(projects, command, "FILE");
        return std::nullopt;
    }
    const std::optional<fs::path>& file = std::string_view(key) == "policy" ? p->policy : p->table;
    if (!file) {
        fmt::print(stderr, "ethos {}: error: no FILE given, and the project {} names no `{}`\n", command,
                   shown(p->root / Project::file_name), key);
        return std::nullopt;
    }
    return shown(*file);
}

bool test_defaults(const Projects& projects, TestOptions& o) {
    const Project* p = projects.active();
    if (o.paths.empty()) {
        if (!p) {
            no_project(projects, "test", "PATH");
            return false;
        }
        if (p->scenarios.empty()) {
            fmt::print(stderr, "ethos test: error: no PATH given, and the project {} names no `scenarios`\n", shown(p->root / Project::file_name));
            return false;
        }
        for (const fs::path& path : p->scenarios) o.paths.push_back(shown(path));
    }
    if (!o.golden_dir.empty()) return true;
    if (!p || !p->golden) {
        if (!p) no_project(projects, "test", "--golden-dir");
        else fmt::print(stderr, "ethos test: error: no --golden-dir given, and the project {} names no `golden`\n", shown(p->root / Project::file_name));
        return false;
    }
    if (o.update && !projects.here) {
        fmt::print(stderr,
                   "ethos test: error: --update would rewrite the golden files of the shipped example in {}\n"
                   "help: run it in your own project (docs/projects.md), or name the folder to write with --golden-dir\n",
                   p->golden->string());
        return false;
    }
    o.golden_dir = shown(*p->golden);
    return true;
}

std::string shown(const fs::path& path) {
    std::error_code ec;
    const fs::path rel = path.lexically_relative(fs::current_path(ec));
    if (ec || rel.empty() || *rel.begin() == "..") return path.string();
    return rel.string();
}

}  // namespace ethos::cli
