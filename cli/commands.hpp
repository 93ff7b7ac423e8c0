// The subcommands of `ethos`. Each returns the process exit code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ethos/project.hpp"
#include "grammar/formatter.hpp"

namespace ethos::cli {

enum Exit : int { ok = 0, failed = 1, bad_input = 2, internal = 3 };

struct Common {
    std::string error_format = "text";  // text | json
    std::optional<std::filesystem::path> stdlib_dir;   // ETHOS_STDLIB; none: the built-in standard library
    std::vector<std::filesystem::path> import_path;    // the project's, then the shipped share/ethos
};

struct CheckOptions {
    bool deny_warnings = false;
    bool quiet = false;              // nothing on stdout when there is no problem
    std::string policy;              // replaces every scenario's policy
};

int run_check(const Common& common, const std::vector<std::string>& files, const CheckOptions& options);
// `ethos fmt`: print the canonical layout, or check, write, diff or list the files it changes.
enum class FmtMode { print, check, write, diff, list };
int run_fmt(const Common& common, const std::vector<std::string>& files, const FormatOptions& options, FmtMode mode);
int run_dump(const Common& common, const std::string& stage, const std::string& file);

struct DecideOptions {
    std::string policy;
    std::string input;
    std::string format = "text";   // text | json
    std::string character;         // overrides the input's
    std::string kb;                // overrides the policy's case file
    std::string governor;          // when the policy has several
    std::string seed;              // of the stated tie-break's random draws; empty: none
};

int run_decide(const Common& common, const DecideOptions& options);

struct SchemaOptions {
    std::string policy;
    std::string governor;          // when the policy has several
};

int run_schema(const Common& common, const SchemaOptions& options);

struct ServeOptions {
    std::vector<std::string> policies;
    std::string socket;                   // a Unix-domain socket to listen on
    std::optional<int> tcp_port;          // a port of 127.0.0.1
    std::string governor;                 // when the policy has several (one policy only)
    std::string kb;                       // replaces the policy's case file (one policy only)
    std::size_t threads = 0;              // 0: one per core
    std::size_t max_clients = 64;
    std::size_t max_line_bytes = 1u << 20;
    std::string socket_mode;              // octal, e.g. 0660
    std::string socket_group;             // a group's name or number
    std::string decision_log;             // a file of JSON lines, one per decision
    std::optional<std::uint64_t> decision_log_max_bytes;
    std::optional<std::size_t> decision_log_keep;
};

int run_serve(const Common& common, const ServeOptions& options);

struct RunOptions {
    std::string scenario_file;     // a scenario file, or a scenario's name (ethos::find_scenario)
    std::string scenario;          // when the file declares several
    std::string policy;            // replaces the scenario's policy
    std::string character;         // replaces the scenario's character
    std::string kb;                // replaces the policy's case file
    std::vector<std::string> sets; // NAME=VALUE: a param or a trait
    std::string steps;             // replaces the step limit
    std::string seed;              // replaces the scenario's seed of its random draws
    std::string format = "text";   // text | json
    std::string svg;               // also draw the timeline into this file
    std::optional<Project> project;              // the project worked in: where a name or path is looked for
    std::filesystem::path shipped_dir;           // the shipped data, looked in last
};

int run_run(const Common& common, const RunOptions& options);

struct TableOptions {
    std::string file;              // declares the table (default: the project's `table`)
    std::string table;             // when the program declares several
    std::string policy;
    std::string kb;
    std::string svg_dir;           // also draw every run's timeline into this folder
    std::string format = "text";   // text, csv or json
    std::vector<std::string> characters;   // these characters of the policy instead of the table's
    std::vector<std::string> sets; // NAME=VALUE, applied to every run
    std::string baseline;          // an earlier `--format json` table: print the cells that changed
};

int run_table(const Common& common, const TableOptions& options);

struct TestOptions {
    std::vector<std::string> paths;  // scenario files or folders (default: the project's `scenarios`)
    std::string golden_dir;          // where the golden outputs live (default: the project's `golden`)
    std::string policy;
    std::string kb;
    bool update = false;             // rewrite the goldens instead of comparing
    std::string select;              // -k: only the tests whose name contains it
    std::string junit;               // --junit: where to write a JUnit XML report
    std::string typed;               // the paths, --golden-dir, --policy, --kb and -k as typed: what a hint repeats
    bool quiet = false;              // -q: no PASS lines, only failures and the tally
    bool prune = false;              // remove the golden files no test uses
    bool coverage = false;           // report what the suite never reached (rules, cases, branches)
    std::string coverage_json;       // --coverage-json: the same report as JSON, to this file
    std::string record;              // LOG[:LINE]: print a decision test file of a decision log's lines
    bool project_paths = false;      // the paths are the project's `scenarios`: the whole golden folder is the suite's
    std::string project_policy;      // the active project's policy: a decision test file's when it names none
    // Goldens are keyed by their file's path from here: the project's root for the project's
    // golden folder, else (--golden-dir, empty) the current folder. scenarios/case1.scenario's
    // `case1` is GOLDEN/scenarios/case1/case1.txt.
    std::filesystem::path key_base;
};

int run_test(const Common& common, const TestOptions& options);

struct InitOptions {
    std::string dir;                 // a new or empty folder
    std::string name;                // --name; empty: the folder's name
};

int run_init(const Common& common, const InitOptions& options);

struct AnalysisFlags {
    std::string file;                // the scenarios (default: the project's `table`)
    std::string policy;
    std::string kb;
    std::string catalogue;           // names the behaviour ids
    std::vector<std::string> fixes;  // TRAIT=VALUE
};

struct TuneOptions {
    AnalysisFlags analysis;
    std::vector<std::string> wants;  // SCENARIO=ID or SCENARIO@STEP=BEHAVIOUR
    std::string format = "text";     // text | json
};

int run_tune(const Common& common, const TuneOptions& options);

struct SweepOptions {
    AnalysisFlags analysis;
    std::string step;                    // the grid's step along every trait (required)
    std::vector<std::string> scenarios;  // default: the tables' scenarios, else all
    std::string csv;                     // the atlas's file (default: stdout, unless svg_dir)
    std::string svg_dir;                 // heat maps, one per scenario and slice
    std::vector<std::string> slices;     // TRAIT=VALUE
    std::string jobs = "1";              // threads
    std::string shard;                   // i/n: the i-th of n parts of the grid
    bool naive = false;                  // run every character instead of exploring once
};

int run_sweep(const Common& common, const SweepOptions& options);

struct LintOptions {
    AnalysisFlags analysis;
    std::string distance;            // L003's limit; empty: the default
    std::string margin;              // L005's margin; empty: the default
    std::string format = "text";     // text | json
    std::vector<std::string> allow;  // codes whose findings are accepted
    std::vector<std::string> deny;   // codes whose findings are errors, even where allowed
};

int run_lint(const Common& common, const LintOptions& options);

}  // namespace ethos::cli
