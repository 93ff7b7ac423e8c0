// Whether checking and linting stay near-linear in the size of their input: the real `ethos`
// binary, on inputs generated at doubling sizes, timed as a user runs it (one process each,
// stdout and stderr discarded). For each input it prints the median seconds per size and the
// ratio of one size's median to the one before (near-linear work gives ratios near 2, quadratic
// work near 4), with the largest peak resident memory of its runs.
//
//   build/bench/scale_bench [rounds] [path/to/ethos]
//
// Inputs (in a temporary folder, removed at exit):
//   list literal   `ethos check` of a policy with one constant list of N integers
//   definitions    `ethos check` of a policy with N constants, each using another
//   case base      `ethos lint scenarios/table1.scenario --kb FILE`, the shipped cases repeated to
//                  N rows (each repeat's wellbeing nudged, so no two rows are the same case)
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

[[noreturn]] void fatal(const std::string& what) {
    std::fprintf(stderr, "scale_bench: %s\n", what.c_str());
    std::exit(2);
}

struct Ran {
    int code;            // the exit code, or -1 on a signal
    double peak_mib;     // the process's peak resident memory
};

// Runs `args` with stdout and stderr sent to /dev/null.
Ran run(const std::vector<std::string>& args) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) fatal("cannot start " + args[0]);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    rusage usage{};
    if (::wait4(pid, &status, 0, &usage) != pid) fatal("wait4");
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, static_cast<double>(usage.ru_maxrss) / 1024.0};
}

void write(const fs::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) fatal("cannot write " + file.string());
}

std::string list_literal(std::size_t n) {
    std::string s = "const many: list<int> = [";
    for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(i % 1000);
    return s + "];\n";
}

std::string definitions(std::size_t n) {
    std::string s = "const c0: int = 1;\n";
    // Each names the one at half its index: every name is looked up, and no chain passes the
    // limit on how deep definitions may refer to one another.
    for (std::size_t i = 1; i < n; ++i) s += "const c" + std::to_string(i) + ": int = c" + std::to_string(i / 2) + " % 7 + 1;\n";
    return s;
}

// The shipped case base repeated to `n` rows; `stakeholder_wellbeing` (a case's column, not a
// feature the query compares) is nudged per repeat.
std::string case_base(const fs::path& shipped, std::size_t n) {
    std::ifstream in(shipped);
    std::string header, line;
    std::getline(in, header);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (line.back() == ',') cells.emplace_back();
        rows.push_back(cells);
    }
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
    const auto column = [&](const std::string& name) {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) fatal(shipped.string() + " has no column " + name);
        return static_cast<std::size_t>(it - names.begin());
    };
    const std::size_t id = column("case_id"), wellbeing = column("stakeholder_wellbeing");
    std::string out = header + "\n";
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::string> r = rows[i % rows.size()];
        r[id] = std::to_string(i + 1);
        const double w = std::atof(r[wellbeing].c_str());
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.6f", std::min(1.0, w + 1e-6 * static_cast<double>(i / rows.size())));
        r[wellbeing] = buffer;
        for (std::size_t c = 0; c < r.size(); ++c) out += (c ? "," : "") + r[c];
        out += "\n";
    }
    return out;
}

struct Input {
    const char* name;
    std::vector<std::size_t> sizes;
    std::function<std::vector<std::string>(std::size_t)> command;   // writes its file, returns the command
    int expected_exit;
};

}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
    const std::string ethos = fs::absolute(argc > 2 ? argv[2] : ETHOS_BINARY).string();
    if (!fs::exists(ethos)) fatal(ethos + " does not exist");
    if (::chdir(ETHOS_SOURCE_DIR) != 0) fatal(std::string("cannot enter ") + ETHOS_SOURCE_DIR);
    char dir_template[] = "/tmp/scale_bench.XXXXXX";
    if (!::mkdtemp(dir_template)) fatal("cannot make a temporary directory");
    const fs::path dir = dir_template;

    const std::vector<Input> inputs = {
        {"list literal", {37'500, 75'000, 150'000, 300'000},
         [&](std::size_t n) {
             write(dir / "list.policy", list_literal(n));
             return std::vector<std::string>{ethos, "check", (dir / "list.policy").string()};
         },
         0},
        {"definitions", {2'500, 5'000, 10'000, 20'000},
         [&](std::size_t n) {
             write(dir / "defs.policy", definitions(n));
             return std::vector<std::string>{ethos, "check", (dir / "defs.policy").string()};
         },
         0},
        {"case base", {25'000, 50'000, 100'000, 200'000},
         [&](std::size_t n) {
             write(dir / "cases.csv", case_base("policies/cases/medication.csv", n));
             return std::vector<std::string>{ethos, "lint", "scenarios/table1.scenario", "--kb", (dir / "cases.csv").string()};
         },
         -2},   // lint's exit depends on its findings (0 or 1); anything else is a failure
    };

    std::printf("scale_bench: %s, median of %d runs per size\n", ethos.c_str(), rounds);
    std::printf("%-13s %9s %10s %7s %10s\n", "input", "size", "median s", "ratio", "peak MiB");
    for (const Input& input : inputs) {
        double before = 0;
        for (std::size_t n : input.sizes) {
            const std::vector<std::string> command = input.command(n);
            std::vector<double> times;
            double peak = 0;
            for (int r = 0; r < rounds; ++r) {
                const auto start = Clock::now();
                const Ran ran = run(command);
                times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
                peak = std::max(peak, ran.peak_mib);
                const bool ok = input.expected_exit == -2 ? (ran.code == 0 || ran.code == 1) : ran.code == input.expected_exit;
                if (!ok) fatal(std::string(input.name) + " of size " + std::to_string(n) + ": exit " + std::to_string(ran.code));
            }
            std::sort(times.begin(), times.end());
            const double median = times[times.size() / 2];
            char ratio[16] = "";
            if (before > 0) std::snprintf(ratio, sizeof ratio, "%.2f", median / before);
            std::printf("%-13s %9zu %10.3f %7s %10.0f\n", input.name, n, median, ratio, peak);
            before = median;
        }
    }
    fs::remove_all(dir);
    return 0;
}
