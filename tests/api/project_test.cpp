// Projects (ethos/project.hpp): the manifest is read into absolute paths, found from any folder
// inside the project, and its import path reaches Policy::load.
#include "ethos/project.hpp"

#include "support.hpp"

namespace ethos::api_test {
namespace {

namespace fs = std::filesystem;

const fs::path root = fs::path(ETHOS_SOURCE_DIR).lexically_normal();

}  // namespace

TEST_CASE("api: the project ethos ships reads into absolute paths under its root") {
    Loaded<Project> loaded = Project::load(root / "ethos.toml");
    REQUIRE_MESSAGE(loaded, loaded.text());
    const Project& p = *loaded.value;
    CHECK(p.root == root);
    CHECK(p.name == "medication");
    CHECK(p.policy == root / "policies" / "facility.policy");
    CHECK(p.scenarios == std::vector<fs::path>{root / "scenarios"});
    CHECK(p.table == root / "scenarios" / "table1.scenario");
    CHECK(p.golden == root / "tests" / "golden");
    CHECK(p.import_path.empty());
    CHECK(p.contains(root / "tests" / "golden" / "new.txt"));
    CHECK_FALSE(p.contains(root / ".." / "elsewhere"));
    CHECK_FALSE(p.contains(root.parent_path()));
}

TEST_CASE("api: a project is found from any folder inside it, and a folder above none has none") {
    CHECK(Project::locate(root / "scenarios") == root / "ethos.toml");
    CHECK(Project::locate(root / "tests" / "projects" / "search" / "sub") == root / "tests" / "projects" / "search" / "ethos.toml");
    CHECK_FALSE(Project::locate("/"));
}

TEST_CASE("api: a bad project file is refused with every problem placed") {
    Loaded<Project> loaded = Project::load(root / "tests" / "projects" / "wrong_type" / "ethos.toml");
    CHECK_FALSE(loaded);
    REQUIRE(loaded.problems.size() == 4);
    CHECK(loaded.problems[0].code == "E0802");
    CHECK(loaded.problems[0].at.line == 1);
    CHECK(loaded.problems[0].at.column == 8);
    CHECK(loaded.problems[1].code == "E0803");
    CHECK(loaded.problems[1].message == "there is no scenario file or folder `a` in the project");
}

TEST_CASE("api: imports not beside their file are found along the project's import path, in order") {
    const fs::path project = root / "tests" / "projects" / "search";
    Loaded<Project> p = Project::load(project / "ethos.toml");
    REQUIRE(p);
    CHECK(p.value->import_path == std::vector<fs::path>{project / "lib"});

    LoadOptions options;
    options.require_knowledge = false;
    Loaded<Policy> without = Policy::load(project / "sub" / "garden.policy", options);
    CHECK_FALSE(without);
    REQUIRE_FALSE(without.problems.empty());
    CHECK(without.problems.front().code == "E0201");

    options.import_path = p.value->import_path;
    Loaded<Policy> with = Policy::load(project / "sub" / "garden.policy", options);
    // Found and checked: what remains is that a lone enum and input make no governor.
    REQUIRE(with.problems.size() == 1);
    CHECK(with.problems.front().message == "the program declares no governor");
}

}  // namespace ethos::api_test
