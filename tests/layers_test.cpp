// Data flows one way (docs/architecture.md): no module includes a header of a module after it.
// The order is written here once; a new module must be placed in it, and an include that reaches
// back up fails this test with the file and the line.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "golden.hpp"

namespace ethos {
namespace {

// Modules by folder, lowest first. Modules of one rank may not include each other, except the
// pairs allowed below.
const std::map<std::string, int>& ranks() {
    static const std::map<std::string, int> r{
        {"grammar", 0},           {"engine/compat", 0},   {"engine/numerics", 0}, {"engine/catalogue", 1},
        {"engine/knowledge", 1},  {"engine/graph", 2},    {"engine/builtins", 2}, {"engine/checker", 3},
        {"engine/governor", 4},   {"engine/scenario", 5}, {"engine/compiler", 6}, {"engine/analysis", 6},
        {"render", 7},            {"api", 8},             {"server", 8},          {"cli", 9},
    };
    return r;
}

// The built-ins are the graph's operations over its values, and the evaluator calls them: one
// layer in two folders.
bool allowed_pair(const std::string& from, const std::string& to) {
    return (from == "engine/graph" && to == "engine/builtins") || (from == "engine/builtins" && to == "engine/graph");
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

}  // namespace ethos
