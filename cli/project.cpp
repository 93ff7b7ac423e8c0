#include "cli/project.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <system_error>

#include "cli/report.hpp"

#ifndef ETHOS_DATA_FROM_BIN
#define ETHOS_DATA_FROM_BIN "../share/ethos"
#endif

namespace ethos::cli {
namespace fs = std::filesystem;

// share/ethos, found first from the binary's own place: an installed tree can move as a whole. In
// the build tree the binary is build/ethos and its data build/share/ethos (cmake/share.cmake).
// Then the search of the library (ETHOS_DATA_DIR, XDG_DATA_DIRS: find_data_dir).
DataSearch data_search() {
    DataSearch search = DataSearch::from_environment();
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) search.first = {(exe.parent_path() / ETHOS_DATA_FROM_BIN).lexically_normal(), exe.parent_path() / "share" / "ethos"};
    return search;
}

fs::path shipped_data_dir() {
    const DataSearch search = data_search();
    Loaded<fs::path> found = find_data_dir(search);
    if (found) return *found.value;
    return search.first.empty() ? fs::path() : search.first.front();   // where messages say it was looked for
}

int run_where(const Common& common, Where what) {
    Loaded<fs::path> found = find_data_dir(data_search());
    if (!found) {
        report(common, found);
        return bad_input;
    }
    if (what == Where::data) {
        fmt::print("{}\n", found.value->string());
        return ok;
    }
    // share/doc/ethos beside share/ethos (cmake/install.cmake; in the build tree, cmake/share.cmake).
    const fs::path docs = found.value->parent_path() / "doc" / "ethos";
    std::error_code ec;
    if (!fs::is_directory(docs, ec)) {
        report_error(common, code::file, "ethos --doc-dir",
                     fmt::format("the documentation is not installed beside the shipped data {}: there is no {}", found.value->string(), docs.string()),
                     "read it in the docs/ folder of the ethos sources");
        return bad_input;
    }
    fmt::print("{}\n", docs.string());
    return ok;
}

namespace {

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
    out.shipped_dir = shipped_data_dir();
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

void no_project(const Common& common, const Projects& projects, const char* command, const char* what) {
    std::error_code ec;
    report_error(common, code::no_default, fmt::format("ethos {}", command),
                 fmt::format("no {} given, and no project here: there is no {} in {} or a folder above it, and no shipped example at {}",
                             what, Project::file_name, fs::current_path(ec).string(), projects.shipped_dir.string()),
                 fmt::format("give the {}, or run in a project (docs/projects.md)", what));
}

}  // namespace

std::optional<std::string> default_file(const Common& common, const Projects& projects, const char* command, const char* key) {
    const bool policy = std::string_view(key) == "policy";
    const char* what = policy ? "POLICY" : "FILE";
    const Project* p = projects.active();
    if (!p) {
        no_project(common, projects, command, what);
        return std::nullopt;
    }
    const std::optional<fs::path>& file = policy ? p->policy : p->table;
    if (!file) {
        report_error(common, code::no_default, fmt::format("ethos {}", command), fmt::format("no {} given, and the project {} names no `{}`", what, shown(p->root / Project::file_name), key));
        return std::nullopt;
    }
    return shown(*file);
}

bool check_defaults(const Common& common, const Projects& projects, std::vector<std::string>& files) {
    if (!files.empty()) return true;
    const Project* p = projects.active();
    if (!p) {
        no_project(common, projects, "check", "FILE");
        return false;
    }
    auto add = [&](const fs::path& path) {
        const std::string s = shown(path);
        if (std::find(files.begin(), files.end(), s) == files.end()) files.push_back(s);
    };
    if (p->policy) add(*p->policy);
    if (p->table) add(*p->table);
    std::vector<std::string> entries;
    for (const fs::path& path : p->scenarios) entries.push_back(shown(path));
    bool bad = false;
    for (const std::string& file : scenario_files(common, entries, bad)) add(file);
    if (bad) return false;
    if (files.empty()) {
        report_error(common, code::no_default, "ethos check", fmt::format("no FILE given, and the project {} names no `policy`, `table` or `scenarios`", shown(p->root / Project::file_name)));
        return false;
    }
    return true;
}

bool fmt_defaults(const Common& common, const Projects& projects, std::vector<std::string>& files) {
    if (!files.empty()) return true;
    std::error_code ec;
    if (!projects.here) {   // never the shipped example: --write would rewrite the install
        report_error(common, code::no_default, "ethos fmt",
                     fmt::format("no FILE given, and no project here: there is no {} in {} or a folder above it", Project::file_name, fs::current_path(ec).string()),
                     "give the files, or run in a project (docs/projects.md)");
        return false;
    }
    const Project& p = *projects.here;
    std::vector<fs::path> found;
    for (auto it = fs::recursive_directory_iterator(p.root, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path& path = it->path();
        if (it->is_directory(ec) && (path.filename().string().starts_with(".") || (p.golden && path == *p.golden))) {
            it.disable_recursion_pending();   // .git and the like, and the goldens
            continue;
        }
        if (it->is_regular_file(ec) && (path.extension() == ".policy" || path.extension() == ".scenario")) found.push_back(path);
    }
    if (ec) {
        report_error(common, code::file, shown(p.root), fmt::format("cannot list the project's files: {}", ec.message()));
        return false;
    }
    std::sort(found.begin(), found.end());
    for (const fs::path& f : found) files.push_back(shown(f));
    if (files.empty()) {
        report_error(common, code::no_default, "ethos fmt", fmt::format("no FILE given, and the project {} has no .policy or .scenario file", shown(p.root / Project::file_name)));
        return false;
    }
    return true;
}

std::vector<std::string> files_under(const std::string& dir, std::string_view extension) {
    std::vector<std::string> found;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().extension() == extension) found.push_back(e.path().string());
    std::sort(found.begin(), found.end());
    return found;
}

std::vector<std::string> scenario_files(const Common& common, const std::vector<std::string>& paths, bool& bad) {
    std::vector<std::string> files;
    for (const std::string& p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            const std::vector<std::string> found = files_under(p, ".scenario");
            files.insert(files.end(), found.begin(), found.end());
        } else if (fs::is_regular_file(p, ec)) {
            files.push_back(p);
        } else {
            report_error(common, code::file, p, "no such file or folder");
            bad = true;
        }
    }
    return files;
}

bool test_defaults(const Common& common, const Projects& projects, TestOptions& o) {
    const Project* p = projects.active();
    if (o.paths.empty()) {
        if (!p) {
            no_project(common, projects, "test", "PATH");
            return false;
        }
        if (p->scenarios.empty()) {
            report_error(common, code::no_default, "ethos test", fmt::format("no PATH given, and the project {} names no `scenarios`", shown(p->root / Project::file_name)));
            return false;
        }
        for (const fs::path& path : p->scenarios) o.paths.push_back(shown(path));
    }
    if (!o.golden_dir.empty()) return true;
    if (!p || !p->golden) {
        if (!p) no_project(common, projects, "test", "--golden-dir");
        else report_error(common, code::no_default, "ethos test", fmt::format("no --golden-dir given, and the project {} names no `golden`", shown(p->root / Project::file_name)));
        return false;
    }
    if (o.update && !projects.here) {
        report_error(common, code::file, "ethos test", fmt::format("--update would rewrite the golden files of the shipped example in {}", p->golden->string()),
                     "run it in your own project (docs/projects.md), or name the folder to write with --golden-dir");
        return false;
    }
    o.golden_dir = shown(*p->golden);
    o.key_base = p->root;   // the project's goldens are keyed from its root, wherever `test` runs
    return true;
}

std::string shown(const fs::path& path) {
    std::error_code ec;
    const fs::path rel = path.lexically_relative(fs::current_path(ec));
    if (ec || rel.empty() || *rel.begin() == "..") return path.string();
    return rel.string();
}

}  // namespace ethos::cli
