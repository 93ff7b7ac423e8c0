// Fuzz target: the command line's flags, through the same parsing and dispatch as the `ethos`
// binary (ethos::cli::run_app, cli/app.hpp). The input's first byte picks the subcommand from a
// fixed list (every one but `serve`, which blocks on its transport; with `--help`, `--version`
// and a word that is no command); the rest is split on NUL and newline into the arguments. A word
// `@N` is the N-th (mod the count) of a fixed list of files: the shipped policies, scenarios,
// case base, requests and goldens, copied into the target's scratch folder, which is its working
// directory and a project (an `ethos.toml`), so that the commands' defaults, `--svg`, `--csv`,
// `fmt --write` and `test --update` all stay inside it; plus a missing file, a folder, `-` (stdin
// is /dev/null) and /dev/null. Any other word is taken as it is, with every `/` made `_` and a
// leading `.` made `_`, so that no argument names a file outside the folder; `serve` is never an
// argument. Arguments that would only make a run long are skipped, not run: `--step` below 1 (5 with
// `--naive`), `--steps` above 300, `--jobs` above 4. stdout and stderr go to /dev/null while a
// command runs (sanitizer reports still reach the real stderr). The exit code must be 0, 1 or 2:
// 3 (an internal error), an exception out of run_app, a crash or a hang is a finding. After a
// command that may have written (`--write`, `--update`, `--svg`, `--csv`), the folder is restored.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/app.hpp"
#include "common.hpp"

namespace {

using namespace ethos;

constexpr const char* commands[] = {"check", "fmt",  "dump", "decide", "schema",    "run",       "table",
                                    "test",  "tune", "lint", "sweep",  "--help",    "--version", "frobnicate"};

// Relative to the scratch folder, which holds copies of the shipped files under their own paths.
constexpr const char* files[] = {
    "policies/facility.policy", "policies/medication/utilities.policy", "policies/characters.policy", "policies/medication/domain.policy",
    "policies/medication/rules.policy", "policies/cases/medication.csv", "scenarios/case1.scenario", "scenarios/case4.scenario",
    "scenarios/table1.scenario", "scenarios/behaviours.scenario", "scenarios/medication_world.scenario", "scenarios",
    "tests/decide/door.policy", "tests/decide/door_cases.csv", "tests/decide/bad_cases.csv", "tests/decide/hour_out_of_range.json",
    "tests/decide/bad_enum.json", "tests/decide/duplicate_key.json", "tests/decide/fault_no_mass.json", "tests/decide/budget_heavy.json",
    "requests/facility.json", "tests/golden", "ethos.toml", "missing.policy", "out.svg", "out.csv", "svgdir", "-", "/dev/null"};

namespace fs = std::filesystem;

// The copies: ethos.toml with the folders it names, the decide tests' files, and one request to
// the facility policy.
void populate(const fs::path& dir) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) fs::remove_all(e.path(), ec);
    const fs::path src = fuzz::source_dir();
    const auto copy = [&](const char* what) {
        fs::create_directories((dir / what).parent_path());
        fs::copy(src / what, dir / what, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    };
    for (const char* what : {"ethos.toml", "policies", "scenarios", "tests/golden", "tests/decide"}) copy(what);
    fs::create_directories(dir / "requests");
    fuzz::write_bytes(dir / "requests" / "facility.json",
                      R"({"character": "arw", "candidates": ["snooze", "acknowledge"], "blackboard": {"reminder": )"
                      R"({"state": "issued", "time": 2, "medicine": "med_a", "followups": 0, "snoozes": 0}, "instruction": "SNOOZE", )"
                      R"("took_meds": false, "missed": 0, "time_since_reminder": 0, "timer_medicine": "med_a", "time_of_day": "day"}})");
}

struct Folder {
    fs::path dir;
    int out = -1, err = -1, null = -1;   // the real stdout and stderr, and /dev/null
};

Folder& folder() {
    static Folder f = [] {
        Folder g;
        g.dir = fuzz::scratch_dir("cli");
        populate(g.dir);
        if (::chdir(g.dir.c_str()) != 0) fuzz::finding("cannot enter the scratch folder");
        g.null = ::open("/dev/null", O_RDWR);
        g.out = ::dup(STDOUT_FILENO);
        g.err = ::dup(STDERR_FILENO);
        if (g.null < 0 || g.out < 0 || g.err < 0 || ::dup2(g.null, STDIN_FILENO) < 0) fuzz::finding("cannot redirect the standard streams");
        // Sanitizer reports go to the real stderr even while the command's goes to /dev/null.
        fuzz::send_sanitizer_reports_to(g.err);
        return g;
    }();
    return f;
}

void quiet(const Folder& f, bool on) {
    std::fflush(stdout);
    std::fflush(stderr);
    std::cout.flush();
    std::cerr.flush();
    ::dup2(on ? f.null : f.out, STDOUT_FILENO);
    ::dup2(on ? f.null : f.err, STDERR_FILENO);
}

std::string sanitized(std::string word) {
    for (char& c : word)
        if (c == '/') c = '_';
    if (!word.empty() && word[0] == '.') word[0] = '_';
    if (word == "serve") word = "serve_";
    return word;
}

// The value of option `flag` in `word` (`--step=0.1`) or in the word after it.
std::vector<std::string> values_of(const std::vector<std::string>& args, std::string_view flag) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string_view a = args[i];
        if (a == flag && i + 1 < args.size()) out.push_back(args[i + 1]);
        if (a.size() > flag.size() && a.starts_with(flag) && a[flag.size()] == '=') out.emplace_back(a.substr(flag.size() + 1));
    }
    return out;
}

bool number(const std::string& s, double& x) {
    if (s.empty()) return false;
    char* end = nullptr;
    x = std::strtod(s.c_str(), &end);
    return end && *end == '\0';
}

// A command that would only run long: a fine grid, many steps, many threads.
bool too_long(const std::vector<std::string>& args) {
    bool naive = false;
    for (const std::string& a : args) naive = naive || a == "--naive" || a.starts_with("--naive=");
    double x = 0;
    for (const std::string& v : values_of(args, "--step"))
        if (number(v, x) && !(x >= (naive ? 5.0 : 1.0))) return true;
    for (const std::string& v : values_of(args, "--steps"))
        if (number(v, x) && !(x <= 300)) return true;
    for (const std::string& v : values_of(args, "--jobs"))
        if (number(v, x) && !(x <= 4)) return true;
    return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Folder& f = folder();
    if (size == 0) return 0;
    std::vector<std::string> args{"ethos", commands[data[0] % std::size(commands)]};
    const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
    for (std::size_t start = 0; start < rest.size();) {
        std::size_t end = rest.find_first_of(std::string_view("\0\n", 2), start);
        if (end == std::string_view::npos) end = rest.size();
        std::string word(rest.substr(start, end - start));
        start = end + 1;
        if (word.size() > 1 && word[0] == '@') {
            word = files[std::strtoul(word.c_str() + 1, nullptr, 10) % std::size(files)];
        } else {
            word = sanitized(std::move(word));
        }
        args.push_back(std::move(word));
        if (args.size() > 24) break;
    }
    if (too_long(args)) return -1;
    bool writes = false;
    for (const std::string& a : args)
        writes = writes || a.starts_with("--write") || a.starts_with("--update") || a.starts_with("--svg") || a.starts_with("--csv");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    int code = 0;
    std::string thrown;
    quiet(f, true);
    try {
        code = cli::run_app(static_cast<int>(args.size()), argv.data());
    } catch (const std::exception& e) {
        thrown = e.what();
    }
    quiet(f, false);
    if (writes) populate(f.dir);
    std::string line;
    for (const std::string& a : args) line += "'" + a + "' ";
    if (!thrown.empty()) fuzz::finding("run_app threw (main would say: internal error, exit 3)", line + "\n" + thrown);
    if (code != 0 && code != 1 && code != 2) fuzz::finding(("exit code " + std::to_string(code)).c_str(), line);
    return 0;
}
