// Data flows one way (docs/architecture.md): no module includes a header of a module after it.
// The order is written here once; a new module must be placed in it (a top-level or engine/ folder
// with C++ sources and no rank fails this test, named), and an include that reaches back up fails
// this test with the file and the line.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "golden.hpp"
#include "support/temp_dir.hpp"

namespace ethos {
namespace {

// Modules by folder, lowest first. Modules of one rank may not include each other, except the
// pairs allowed below. The checker and the governor share a rank: the governor runs what the
// compiler writes from the checker's output, and sees of the checker only what engine/shape holds.
const std::map<std::string, int>& ranks() {
    static const std::map<std::string, int> r{
        {"grammar", 0},          {"engine/compat", 0},   {"engine/numerics", 0},   {"engine/catalogue", 1},
        {"engine/knowledge", 1}, {"engine/shape", 1},    {"engine/graph", 2},      {"engine/builtins", 2},
        {"engine/reductions", 2}, {"engine/checker", 3}, {"engine/governor", 3},   {"engine/scenario", 5},
        {"engine/compiler", 6},  {"engine/analysis", 6}, {"render", 7},            {"api", 8},
        {"server", 8},           {"cli", 9},
    };
    return r;
}

// The built-ins and the reductions are the graph's operations over its values, and the evaluator
// and its kernels call them: one layer in three folders (the built-ins and the reductions do not
// include each other).
bool allowed_pair(const std::string& from, const std::string& to) {
    auto graph_and = [&](const char* other) {
        return (from == "engine/graph" && to == other) || (from == other && to == "engine/graph");
    };
    return graph_and("engine/builtins") || graph_and("engine/reductions");
}

// Folders with C++ sources that are not layers of the engine but its users, through the public
// headers or the engine's own: each may include any module, and no module includes them.
const std::map<std::string, std::string>& outside() {
    static const std::map<std::string, std::string> o{
        {"include", "the public headers, which api/ implements"},
        {"tests", "the tests"},
        {"bench", "the benchmarks"},
        {"fuzz", "the fuzz targets"},
        {"examples", "programs using the public API"},
    };
    return o;
}

bool is_source(const std::filesystem::path& p) {
    const std::string name = p.filename().string();
    for (const char* ext : {".cpp", ".hpp", ".h", ".cc", ".cpp.in", ".hpp.in"})
        if (name.ends_with(ext)) return true;
    return false;
}

// The top-level and engine/ folders under `root` that hold C++ sources (anywhere below them) but
// have no rank and are not outside the layers, one line each naming the folder. A build folder
// (one with a CMakeCache.txt) and a hidden one are not the project's.
std::string unranked(const std::filesystem::path& root) {
    namespace fs = std::filesystem;
    auto has_sources = [](const fs::path& dir) {
        std::error_code ec;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
            if (it->is_regular_file() && is_source(it->path())) return true;
        return false;
    };
    std::vector<std::string> folders;
    for (const auto& top : fs::directory_iterator(root)) {
        const std::string name = top.path().filename().string();
        if (!top.is_directory() || name.starts_with(".") || fs::exists(top.path() / "CMakeCache.txt")) continue;
        if (name == "engine") {
            for (const auto& sub : fs::directory_iterator(top.path()))
                if (sub.is_directory()) folders.push_back("engine/" + sub.path().filename().string());
            continue;
        }
        folders.push_back(name);
    }
    std::sort(folders.begin(), folders.end());
    std::string out;
    for (const std::string& f : folders)
        if (!ranks().contains(f) && !outside().contains(f) && has_sources(root / f))
            out += fmt::format("{} holds C++ sources but has no rank: place it in ranks() of tests/layers_test.cpp "
                               "(or, for a user of the engine, in outside())\n", f);
    return out;
}

// The quoted header of an `#include "…"` line, or nothing. (Not std::regex: g++ 12 at -O3 under
// the sanitizers warns inside it.)
std::optional<std::string> included(const std::string& line) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] != '#') return std::nullopt;
    i = line.find_first_not_of(" \t", i + 1);
    if (i == std::string::npos || line.compare(i, 7, "include") != 0) return std::nullopt;
    const std::size_t open = line.find_first_not_of(" \t", i + 7);
    if (open == std::string::npos || line[open] != '"') return std::nullopt;
    const std::size_t close = line.find('"', open + 1);
    if (close == std::string::npos) return std::nullopt;
    return line.substr(open + 1, close - open - 1);
}

// The module a path inside the tree belongs to: its first folder, or `engine/x`.
std::optional<std::string> module_of(const std::string& path) {
    const auto slash = path.find('/');
    if (slash == std::string::npos) return std::nullopt;
    std::string m = path.substr(0, slash);
    if (m == "engine") {
        const auto next = path.find('/', slash + 1);
        if (next == std::string::npos) return std::nullopt;
        m = path.substr(0, next);
    }
    return m;
}

}  // namespace

TEST_CASE("layers: no module includes a header of a module after it") {
    namespace fs = std::filesystem;
    std::size_t files = 0, includes = 0;
    std::string problems;
    for (const auto& ranked : ranks()) {
        const std::string& module = ranked.first;   // not a structured binding: clang 14 cannot use one in doctest's checks
        const int rank = ranked.second;
        const fs::path dir = test::source_dir() / module;
        REQUIRE_MESSAGE(fs::is_directory(dir), module);
        for (const auto& entry : fs::recursive_directory_iterator(dir)) {
            const std::string ext = entry.path().extension().string();
            if (ext != ".cpp" && ext != ".hpp" && ext != ".in") continue;
            const std::string rel = fs::relative(entry.path(), test::source_dir()).generic_string();
            if (module_of(rel) != module) continue;   // engine/x is walked as its own module
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int n = 1; std::getline(in, line); ++n) {
                const auto header = included(line);
                if (!header) continue;
                const auto target = module_of(*header);
                if (!target || !ranks().contains(*target)) continue;   // the public headers (ethos/), a sibling file
                ++includes;
                const int to = ranks().at(*target);
                if (*target == module || to < rank || allowed_pair(module, *target)) continue;
                problems += fmt::format("{}:{}: {} includes {} ({} is not below {})\n", rel, n, module, *header, *target, module);
            }
        }
    }
    CHECK_MESSAGE(problems.empty(), problems);
    CHECK(files > 100);      // the walk found the tree
    CHECK(includes > 300);
}

TEST_CASE("layers: every top-level and engine/ folder with C++ sources has a rank") {
    const std::string problems = unranked(test::source_dir());
    CHECK_MESSAGE(problems.empty(), problems);
}

TEST_CASE("layers: a new folder with sources and no rank fails, named, but not one without sources, a build folder or an outside one") {
    const test::TempDir tree("layers");
    namespace fs = std::filesystem;
    for (const char* dir : {"grammar", "engine/graph", "engine/planner", "robots/arm", "docs", "build-asan", "tests", ".cache"})
        fs::create_directories(tree.path() / dir);
    tree.write("grammar/parser.cpp", "");
    tree.write("engine/graph/graph.hpp", "");
    tree.write("engine/planner/path.hpp", "");      // a new engine module
    tree.write("robots/arm/reach.cpp", "");         // a new top-level module, its sources one folder down
    tree.write("docs/language.md", "");             // no sources
    tree.write("build-asan/CMakeCache.txt", "");    // a build folder
    tree.write("build-asan/stdlib_embedded.cpp", "");
    tree.write("tests/t.cpp", "");
    tree.write(".cache/x.cpp", "");
    CHECK(unranked(tree.path()) ==
          "engine/planner holds C++ sources but has no rank: place it in ranks() of tests/layers_test.cpp (or, for a user of "
          "the engine, in outside())\n"
          "robots holds C++ sources but has no rank: place it in ranks() of tests/layers_test.cpp (or, for a user of the "
          "engine, in outside())\n");
}

}  // namespace ethos
