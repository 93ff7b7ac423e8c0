// Projects (ethos/project.hpp): the manifest is read into absolute paths, found from any folder
// inside the project, and its import path reaches Policy::load.
#include "ethos/project.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>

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

namespace ethos::api_test {

namespace {

// A fresh folder under the system's temporary one, removed at the end of the test.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

std::string file_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const fs::path facility_template = root / "templates" / "facility";

}  // namespace

TEST_CASE("api: Project::create writes every file of the template, named, and loads the new project") {
    TempDir tmp("ethos-create");
    const fs::path dir = tmp.path / "st-anne";
    Loaded<Project> made = Project::create(dir, facility_template);
    REQUIRE_MESSAGE(made, made.text());
    CHECK(made.value->name == "st-anne");
    CHECK(made.value->root == dir);
    CHECK(made.value->policy == dir / "facility.policy");
    CHECK(made.value->table == dir / "table.scenario");
    CHECK(made.value->golden == dir / "golden");
    // Every template file.
    for (const char* f : {"ethos.toml", "README.md", "facility.policy", "characters.policy", "table.scenario", "behaviours.scenario",
                          "scenarios/takes_medicine.scenario"})
        CHECK_MESSAGE(file_text(dir / f) != "", f);
    // The shipped case base, then the 22 cases that cover the table's queries (facility.policy).
    const std::string cases = file_text(dir / "cases.csv"), shipped = file_text(root / "policies" / "cases" / "medication.csv");
    CHECK(cases.starts_with(shipped));
    CHECK(std::count(cases.begin(), cases.end(), '\n') == std::count(shipped.begin(), shipped.end(), '\n') + 22);
    CHECK(cases.ends_with("\n85,0,med_c,Insulin,3,2,2,3,0,1,,day,0,0.975,0.6819,remind_medication,1,wellbeing\n"));
    CHECK(file_text(dir / "README.md").starts_with("# st-anne\n"));
    CHECK(file_text(dir / "ethos.toml").find("{{name}}") == std::string::npos);
}

TEST_CASE("api: Project::create escapes the name for TOML and takes an empty folder") {
    TempDir tmp("ethos-create-name");
    Loaded<Project> made = Project::create(tmp.path, facility_template, "St \"Anne\" \\ Co");
    REQUIRE_MESSAGE(made, made.text());
    CHECK(made.value->name == "St \"Anne\" \\ Co");
    CHECK(file_text(tmp.path / "ethos.toml").find("name = \"St \\\"Anne\\\" \\\\ Co\"\n") != std::string::npos);
}

TEST_CASE("api: Project::create never writes into a folder that holds anything, nor from a missing template") {
    TempDir tmp("ethos-create-refused");
    std::ofstream(tmp.path / "notes.txt") << "ours\n";
    Loaded<Project> refused = Project::create(tmp.path, facility_template);
    CHECK_FALSE(refused);
    REQUIRE(refused.problems.size() == 1);
    CHECK(refused.problems[0].code == "E0805");
    CHECK(refused.text() == tmp.path.string() +
                                ": error[E0805]: this folder exists and is not empty: a new project is written only into a new or "
                                "empty folder\n  help: choose another folder; nothing was written\n");
    CHECK(file_text(tmp.path / "notes.txt") == "ours\n");
    CHECK(std::distance(fs::directory_iterator(tmp.path), fs::directory_iterator()) == 1);

    Loaded<Project> no_template = Project::create(tmp.path / "new", tmp.path / "nowhere");
    CHECK_FALSE(no_template);
    CHECK(no_template.text() == (tmp.path / "nowhere").string() + ": error[E0805]: there is no project template here\n");
    CHECK_FALSE(fs::exists(tmp.path / "new"));

    Loaded<Project> bad_name = Project::create(tmp.path / "new", facility_template, "a\nb");
    CHECK_FALSE(bad_name);
    CHECK(bad_name.problems.at(0).message == "the project needs a name without control characters");
}

}  // namespace ethos::api_test

namespace ethos::api_test {

TEST_CASE("api: the template's catalogue starts as the paper's, entry for entry") {
    // Copied because its import differs (the domain by name); this keeps the two from drifting.
    auto entries = [](const fs::path& p) {
        std::ifstream in(p);
        std::string all;
        for (std::string line; std::getline(in, line);)
            if (line.size() > 2 && line.starts_with("  ") && std::isdigit(static_cast<unsigned char>(line[2]))) all += line + "\n";
        return all;
    };
    const std::string paper = entries(root / "scenarios" / "behaviours.scenario");
    CHECK(std::count(paper.begin(), paper.end(), '\n') == 7);
    CHECK(entries(root / "templates" / "facility" / "behaviours.scenario") == paper);
}

// The shipped data (ethos/project.hpp): ETHOS_DATA_DIR, then ethos/ under XDG_DATA_DIRS; the
// source tree holds it as share/ethos does.
TEST_CASE("api: find_data_dir searches ETHOS_DATA_DIR, then XDG_DATA_DIRS in order, and names every place it searched") {
    TempDir tmp("ethos-data-search");
    fs::create_directories(tmp.path / "share");
    fs::create_directory_symlink(root, tmp.path / "share" / "ethos");
    fs::create_directories(tmp.path / "empty" / "ethos");

    DataSearch set;
    set.ethos_data_dir = root.string();
    set.xdg_data_dirs = (tmp.path / "share").string();   // never reached
    Loaded<fs::path> found = find_data_dir(set);
    REQUIRE_MESSAGE(found, found.text());
    CHECK(*found.value == root);

    DataSearch xdg;
    xdg.ethos_data_dir = "";   // empty: as if unset
    xdg.xdg_data_dirs = "share:" + (tmp.path / "empty").string() + "::" + (tmp.path / "share").string();
    found = find_data_dir(xdg);
    REQUIRE_MESSAGE(found, found.text());
    CHECK(*found.value == tmp.path / "share" / "ethos");

    DataSearch first;   // what the CLI puts first: the folder beside its binary
    first.first = {tmp.path / "nowhere", root};
    first.ethos_data_dir = (tmp.path / "empty").string();
    found = find_data_dir(first);
    REQUIRE_MESSAGE(found, found.text());
    CHECK(*found.value == root);

    DataSearch wrong;
    wrong.ethos_data_dir = (tmp.path / "empty").string();
    wrong.xdg_data_dirs = (tmp.path / "share").string();   // not searched past a wrong setting
    found = find_data_dir(wrong);
    CHECK_FALSE(found);
    CHECK(found.text() == "ETHOS_DATA_DIR: error[E0807]: ETHOS_DATA_DIR is `" + (tmp.path / "empty").string() +
                              "`, which is not ethos's shipped data (share/ethos): it has no ethos.toml and policies/ folder\n"
                              "  help: set it to the share/ethos folder of the install, or unset it to search XDG_DATA_DIRS (docs/api.md)\n");
    wrong.ethos_data_dir = (tmp.path / "missing").string();
    CHECK(find_data_dir(wrong).problems.at(0).message.ends_with(": there is no such folder"));

    DataSearch none;
    none.xdg_data_dirs = "lib:" + (tmp.path / "empty").string();
    found = find_data_dir(none);
    CHECK_FALSE(found);
    CHECK(found.text() == "ethos: error[E0808]: cannot find ethos's shipped data (share/ethos); searched ETHOS_DATA_DIR (not set), " +
                              (tmp.path / "empty" / "ethos").string() + "; not searched, being relative: lib\n"
                              "  help: set ETHOS_DATA_DIR to the share/ethos folder of the install, or put the install's share folder in XDG_DATA_DIRS (docs/api.md)\n");
    none.xdg_data_dirs.reset();   // the XDG default
    found = find_data_dir(none);
    if (!fs::exists("/usr/local/share/ethos") && !fs::exists("/usr/share/ethos"))
        CHECK(found.problems.at(0).message ==
              "cannot find ethos's shipped data (share/ethos); searched ETHOS_DATA_DIR (not set), /usr/local/share/ethos, /usr/share/ethos "
              "(XDG_DATA_DIRS is not set: its default)");
}

TEST_CASE("api: Project::load_policy loads a new project's policy with the shipped data found at run time") {
    TempDir tmp("ethos-load-policy");
    REQUIRE(Project::create(tmp.path / "st-anne", facility_template));
    Loaded<Project> project = Project::load(tmp.path / "st-anne" / "ethos.toml");
    REQUIRE_MESSAGE(project, project.text());

    DataSearch data;
    data.ethos_data_dir = root.string();
    Loaded<Policy> loaded = project.value->load_policy({}, data);
    REQUIRE_MESSAGE(loaded, loaded.text());
    CHECK(loaded.value->name() == "house_governor");
    CHECK(loaded.value->character("house").ok());

    // Found nowhere: why, then only the imports that would have been found there.
    DataSearch none;
    none.xdg_data_dirs = (tmp.path / "nowhere").string();
    loaded = project.value->load_policy({}, none);
    CHECK_FALSE(loaded);
    REQUIRE(loaded.problems.size() >= 2);
    CHECK(loaded.problems[0].code == "E0808");
    for (std::size_t i = 1; i < loaded.problems.size(); ++i) CHECK(loaded.problems[i].code == "E0201");
    CHECK(loaded.text().find("policies/medication/domain.policy") != std::string::npos);

    // A project with no policy.
    fs::create_directories(tmp.path / "bare");
    std::ofstream(tmp.path / "bare" / "ethos.toml") << "name = \"bare\"\n";
    project = Project::load(tmp.path / "bare" / "ethos.toml");
    REQUIRE_MESSAGE(project, project.text());
    loaded = project.value->load_policy({}, data);
    CHECK_FALSE(loaded);
    CHECK(loaded.text() == (tmp.path / "bare" / "ethos.toml").string() + ": error[E0809]: the project names no `policy` to load\n"
                               "  help: name the project's policy file in ethos.toml: `policy = \"facility.policy\"` (docs/projects.md)\n");
}

TEST_CASE("api: a single string is accepted where the project file takes an array of strings, as an array of one") {
    TempDir tmp("ethos-project-strings");
    fs::create_directories(tmp.path / "scenarios");
    fs::create_directories(tmp.path / "lib");
    std::ofstream(tmp.path / "ethos.toml") << "scenarios = \"scenarios\"\nimport_path = \"lib\"\n";
    Loaded<Project> loaded = Project::load(tmp.path / "ethos.toml");
    REQUIRE_MESSAGE(loaded, loaded.text());
    CHECK(loaded.value->scenarios == std::vector<fs::path>{tmp.path / "scenarios"});
    CHECK(loaded.value->import_path == std::vector<fs::path>{tmp.path / "lib"});
}

}  // namespace ethos::api_test
