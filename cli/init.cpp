// `ethos init DIR`: a care home's own project (docs/projects.md), written from the template that
// ethos ships (share/ethos/templates/facility), with its golden files written by the same code as
// `ethos test --update`, so that `ethos test` passes in it at once.
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "cli/project.hpp"
#include "cli/report.hpp"

namespace ethos::cli {

namespace fs = std::filesystem;

int run_init(const Common& common, const InitOptions& o) {
    // The template is in the shipped data: found nowhere, the error names where it was looked for.
    Loaded<fs::path> data = find_data_dir(data_search());
    if (!data) {
        report(common, data);
        return bad_input;
    }
    const fs::path shipped = *data.value;
    Loaded<Project> created = Project::create(o.dir, shipped / "templates" / "facility", o.name);
    report(common, created);
    if (!created) return bad_input;
    const Project& project = *created.value;

    std::vector<std::string> written;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(o.dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec)) written.push_back(it->path().lexically_relative(o.dir).string());
    std::sort(written.begin(), written.end());
    fmt::print("ethos init: wrote the project `{}` in {}: {}\n", project.name, o.dir, fmt::join(written, ", "));

    // Its goldens, as `ethos test --update` in the new folder would write them.
    TestOptions test;
    for (const fs::path& p : project.scenarios) test.paths.push_back(shown(p));
    if (project.golden) test.golden_dir = shown(*project.golden);
    test.update = true;
    test.key_base = project.root;
    test.quiet = true;
    Common in_project = common;
    in_project.import_path.clear();
    for (const fs::path& dir : project.import_path) in_project.import_path.push_back(shown(dir));
    if (fs::is_directory(shipped, ec)) in_project.import_path.push_back(shipped);
    if (const int exit = run_test(in_project, test); exit != ok) {
        report_error(common, code::tests, "ethos init", "the new project's tests do not pass; its files are left as written");
        return exit;
    }
    fmt::print("next: cd {} && ethos table\n", o.dir);
    return ok;
}

}  // namespace ethos::cli
