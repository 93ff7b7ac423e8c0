// Fuzz target: the project file. The bytes are an `ethos.toml` in a scratch folder laid out as a
// small project (a policy, a scenarios folder, a table, a lib folder, a file outside it); the
// project is located from a folder inside it and loaded (ethos::Project). Any problem is a pass if
// it is placed (a code, and a line for a problem of the text). A project that loads must keep its
// promises (include/ethos/project.hpp): an absolute root, the folder the file is in; every path
// absolute and normalised, each existing but the golden folder, which lies inside the project.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "common.hpp"
#include "ethos/project.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ethos;

const fs::path& project_dir() {
    static const fs::path dir = [] {
        const fs::path root = fuzz::scratch_dir("project");
        const fs::path d = root / "home";
        fs::create_directories(d / "policies");
        fs::create_directories(d / "scenarios" / "inner");
        fs::create_directories(d / "lib");
        fuzz::write_bytes(d / "policies" / "facility.policy", "// a policy\n");
        fuzz::write_bytes(d / "scenarios" / "table.scenario", "// a table\n");
        fuzz::write_bytes(root / "outside.policy", "// outside the project\n");
        return d;
    }();
    return dir;
}

bool normal_absolute(const fs::path& p) { return p.is_absolute() && p == p.lexically_normal(); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fs::path& dir = project_dir();
    const fs::path manifest = dir / Project::file_name;
    fuzz::write_bytes(manifest, std::string_view(reinterpret_cast<const char*>(data), size));
    const std::optional<fs::path> found = Project::locate(dir / "scenarios" / "inner");
    if (!found || fs::path(*found).lexically_normal() != manifest.lexically_normal()) fuzz::finding("the project file is not located from inside");
    const Loaded<Project> loaded = Project::load(*found);
    for (const Problem& p : loaded.problems) {
        if (p.code.empty()) fuzz::finding("a project problem without a code", p.text);
        if (p.text.empty()) fuzz::finding("a project problem without a text", p.message);
    }
    if (!loaded.ok()) {
        if (loaded.problems.empty()) fuzz::finding("a project refused without a problem");
        return 0;
    }
    const Project& p = *loaded.value;
    std::error_code ec;
    if (!normal_absolute(p.root) || !fs::equivalent(p.root, dir, ec)) fuzz::finding("the project's root is not the folder of its file", p.root.string());
    const auto existing = [&](const fs::path& path, const char* what) {
        if (!normal_absolute(path)) fuzz::finding("a project path is not absolute and normal", what);
        if (!fs::exists(path, ec)) fuzz::finding("a project path does not exist", what);
    };
    if (p.policy) existing(*p.policy, "policy");
    if (p.table) existing(*p.table, "table");
    for (const fs::path& s : p.scenarios) existing(s, "scenarios");
    for (const fs::path& i : p.import_path) existing(i, "import_path");
    if (p.golden && (!normal_absolute(*p.golden) || !p.contains(*p.golden))) fuzz::finding("the golden folder is outside the project", p.golden->string());
    return 0;
}
