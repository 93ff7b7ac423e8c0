// The `ethos` command line's parsing and dispatch (run_app, cli/app.hpp), apart from main() so
// that a fuzz target can call it (fuzz/cli.cpp). Parsing the command line is CLI11's job; every
// subcommand lives in its own file. Exit codes: 0 ok, 1 a check or test failed, 2 bad input or
// usage, 3 internal error.
#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/manual.hpp"
#include "cli/project.hpp"
#include "cli/report.hpp"

#ifndef ETHOS_VERSION
#define ETHOS_VERSION "0.0.0"
#endif

namespace ethos::cli {

int run_app(int argc, char** argv) {
    CLI::App app{"ethos — an ethical governor for care robots, tuned by character and knowledge base", "ethos"};
    app.set_version_flag("--version", "ethos " ETHOS_VERSION);
    app.require_subcommand(1);
    // Answered at once, without a command: where the shipped data and the docs are (docs/projects.md),
    // and, hidden, the manual pages written by the build (cli/manual.hpp).
    std::optional<Where> where;
    std::string man_dir;
    app.add_flag_callback("--data-dir", [&] { where = Where::data; throw CLI::Success(); },
                          "Print the folder of the shipped data (share/ethos) and exit");
    app.add_flag_callback("--doc-dir", [&] { where = Where::docs; throw CLI::Success(); },
                          "Print the folder of the installed documentation (share/doc/ethos) and exit");
    app.add_option_function<std::string>("--write-man-pages", [&](const std::string& dir) { man_dir = dir; throw CLI::Success(); })->group("");
    Common common;
    // The standard library is built in; ETHOS_STDLIB names a folder that replaces it.
    if (const char* env_stdlib = std::getenv("ETHOS_STDLIB"); env_stdlib && *env_stdlib) common.stdlib_dir = env_stdlib;
    auto add_error_format = [&](CLI::App* sub) {
        sub->add_option("--error-format", common.error_format, "How diagnostics are printed")
            ->check(CLI::IsMember({"text", "json"}));
    };

    std::vector<std::string> files;
    bool deny_warnings = false;
    auto* check = app.add_subcommand("check", "Parse and check policy and scenario files with their imports");
    check->add_option("FILE", files, "Files to check (default: the project's policy, table and scenarios)");
    check->add_flag("--deny-warnings", deny_warnings, "Treat warnings as errors");
    bool check_quiet = false;
    check->add_flag("-q,--quiet", check_quiet, "Print nothing when there is no problem");
    std::string check_policy;
    check->add_option("--policy", check_policy, "A policy file instead of the scenarios' own");
    add_error_format(check);

    InitOptions init_options;
    auto* init = app.add_subcommand("init", "Write a care home's own project: a policy, characters, case base, table and goldens to start from");
    init->add_option("DIR", init_options.dir, "A new or empty folder")->required();
    init->add_option("--name", init_options.name, "The project's name (default: the folder's name)");
    add_error_format(init);

    bool fmt_check = false, fmt_write = false, fmt_diff = false, fmt_list = false;
    auto* fmt_cmd = app.add_subcommand("fmt", "Print files in the canonical layout");
    fmt_cmd->add_option("FILE", files, "Files to format (default: the project's .policy and .scenario files)");
    auto* check_flag = fmt_cmd->add_flag("--check", fmt_check, "Exit 1 if a file is not formatted; change nothing");
    auto* write_flag = fmt_cmd->add_flag("--write", fmt_write, "Rewrite files in place")->excludes(check_flag);
    auto* diff_flag = fmt_cmd->add_flag("--diff", fmt_diff, "Print a unified diff of each file the layout changes; exit 1 if any")
                          ->excludes(check_flag)->excludes(write_flag);
    fmt_cmd->add_flag("--list", fmt_list, "Print the names of the files the layout changes; exit 1 if any")
        ->excludes(check_flag)->excludes(write_flag)->excludes(diff_flag);
    FormatOptions format_options;
    fmt_cmd->add_option("--width", format_options.width, "The columns a line may take (default 100)")->check(CLI::Range(20, 1000));
    add_error_format(fmt_cmd);

    std::string stage;
    std::string dump_file;
    auto* dump = app.add_subcommand("dump", "Print a program after one stage of the pipeline");
    dump->add_option("--stage", stage, "ast, checked or graph")->required()->check(CLI::IsMember({"ast", "checked", "graph"}));
    dump->add_option("FILE", dump_file, "The file to dump")->required();
    add_error_format(dump);

    DecideOptions decide_options;
    auto* decide = app.add_subcommand("decide", "Ask the governor for one decision, from a JSON blackboard");
    decide->add_option("POLICY", decide_options.policy, "The policy file (default: the project's `policy`)");
    decide->add_option("--input", decide_options.input, "The decision's JSON: character, candidates, blackboard (- for stdin)")->required();
    decide->add_option("--format", decide_options.format, "text or json")->check(CLI::IsMember({"text", "json"}));
    decide->add_option("--character", decide_options.character, "A character of the policy, instead of the input's");
    decide->add_option("--kb", decide_options.kb, "A case file instead of the policy's");
    decide->add_option("--governor", decide_options.governor, "The governor to use when the policy has several");
    decide->add_option("--seed", decide_options.seed, "The seed of the tie-break's random draws (an integer of any size)");
    add_error_format(decide);

    SchemaOptions schema_options;
    auto* schema = app.add_subcommand("schema", "Print the JSON Schema (2020-12) of the policy's decision request");
    schema->add_option("POLICY", schema_options.policy, "The policy file (default: the project's `policy`)");
    schema->add_option("--governor", schema_options.governor, "The governor to use when the policy has several");
    add_error_format(schema);

    ServeOptions serve_options;
    auto* serve = app.add_subcommand("serve", "Keep policies loaded and answer JSON-RPC requests on stdio, a Unix socket or loopback TCP");
    serve->add_option("POLICY", serve_options.policies, "Policy files, each served under its governor's name (default: the project's `policy`)");
    serve->add_option("--socket", serve_options.socket, "Listen on this Unix-domain socket");
    serve->add_option("--tcp", serve_options.tcp_port, "Listen on this TCP port of 127.0.0.1 (0: a free one, printed on stderr)")
        ->check(CLI::Range(0, 65535));
    serve->add_option("--governor", serve_options.governor, "The governor to use when the policy has several");
    serve->add_option("--kb", serve_options.kb, "A case file instead of the policy's");
    serve->add_option("--threads", serve_options.threads, "Threads answering clients (default: one per core)")->check(CLI::Range(1, 256));
    serve->add_option("--max-clients", serve_options.max_clients, "Clients connected at once (default 64)")->check(CLI::Range(1, 65536));
    serve->add_option("--max-line-bytes", serve_options.max_line_bytes, "The longest request line (default 1048576)")
        ->check(CLI::Range(std::size_t{64}, std::size_t{1} << 30));
    serve->add_option("--socket-mode", serve_options.socket_mode, "The --socket file's mode, in octal (default: 0777 less the umask)");
    serve->add_option("--socket-group", serve_options.socket_group, "The --socket file's group, by name or number");
    serve->add_option("--decision-log", serve_options.decision_log, "Append a JSON line for every decision answered to this file");
    serve->add_option("--decision-log-max-bytes", serve_options.decision_log_max_bytes, "Rotate the decision log past this size (default 16777216)")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 50));
    serve->add_option("--decision-log-keep", serve_options.decision_log_keep, "Rotated decision logs kept, FILE.1 to FILE.K (default 8)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1000}));
    add_error_format(serve);

    RunOptions run_options;
    auto* run_cmd = app.add_subcommand("run", "Run a scenario: the timeline, the explanations, optionally an SVG");
    run_cmd->add_option("SCENARIO", run_options.scenario_file, "A scenario file, or a scenario's name (looked for in the project, then the shipped data)")->required();
    run_cmd->add_option("--scenario", run_options.scenario, "The scenario to run when the file declares several");
    run_cmd->add_option("--policy", run_options.policy, "A policy file instead of the scenario's");
    run_cmd->add_option("--character", run_options.character, "A character of the policy instead of the scenario's");
    run_cmd->add_option("--kb", run_options.kb, "A case file instead of the policy's");
    run_cmd->add_option("--set", run_options.sets, "NAME=VALUE: a param of the world or a trait of the character");
    run_cmd->add_option("--steps", run_options.steps, "The number of steps instead of the scenario's");
    run_cmd->add_option("--seed", run_options.seed, "The seed of random(), randrange, choice and shuffle (an integer of any size); wins over the scenario's `seed`");
    run_cmd->add_option("--format", run_options.format, "text or json")->check(CLI::IsMember({"text", "json"}));
    run_cmd->add_option("--svg", run_options.svg, "Also draw the timeline into this SVG file");
    add_error_format(run_cmd);

    TableOptions table_options;
    auto* table_cmd = app.add_subcommand("table", "Run every scenario of a table with each of its characters: the paper's Table 1");
    table_cmd->add_option("FILE", table_options.file, "The file declaring the table (default: the project's `table`)");
    table_cmd->add_option("--table", table_options.table, "The table to print when the program declares several");
    table_cmd->add_option("--policy", table_options.policy, "A policy file instead of the scenarios'");
    table_cmd->add_option("--kb", table_options.kb, "A case file instead of the policy's");
    table_cmd->add_option("--svg", table_options.svg_dir, "Also draw every run's timeline into this folder");
    table_cmd->add_option("--format", table_options.format, "text, csv or json")->check(CLI::IsMember({"text", "csv", "json"}));
    table_cmd->add_option("--characters", table_options.characters, "A,B: these characters of the policy instead of the table's")
        ->delimiter(',');
    table_cmd->add_option("--set", table_options.sets, "NAME=VALUE: a param of the world or a trait, in every run");
    table_cmd->add_option("--baseline", table_options.baseline,
                          "An earlier table written with --format json: also print the cells that changed (exit 1 when any did)");
    add_error_format(table_cmd);

    TestOptions test_options;
    auto* test_cmd = app.add_subcommand("test", "Run scenarios and tables: check their expectations and compare outputs with golden files");
    test_cmd->add_option("PATH", test_options.paths, "Scenario files or folders (default: the project's `scenarios`)");
    test_cmd->add_option("--golden-dir", test_options.golden_dir, "Where the golden outputs live (default: the project's `golden`)");
    test_cmd->add_option("--policy", test_options.policy, "A policy file instead of the scenarios'");
    test_cmd->add_option("--kb", test_options.kb, "A case file instead of the policy's");
    test_cmd->add_flag("--update", test_options.update, "Rewrite the golden files with the current outputs");
    test_cmd->add_option("-k", test_options.select, "Only the tests whose name (as PASS and FAIL print it) contains this text");
    test_cmd->add_option("--junit", test_options.junit, "Also write the results as a JUnit XML report to this file");
    test_cmd->add_flag("-q,--quiet", test_options.quiet, "Print only the failures and the tally");
    auto* prune_flag = test_cmd->add_flag("--prune", test_options.prune, "Remove the golden files that no test uses (docs/testing.md)");
    test_cmd->add_flag("--coverage", test_options.coverage, "Report the rules, cases and branches of the policies that no test reached");
    test_cmd->add_option("--coverage-json", test_options.coverage_json, "Also write the coverage report as JSON to this file");
    auto* record_option = test_cmd->add_option("--record", test_options.record,
                                               "Print a decision test file of a decision log's lines (LOG, or LOG:LINE for one) and run nothing");
    for (const char* other : {"PATH", "--golden-dir", "--policy", "--kb", "--update", "-k", "--junit", "--coverage", "--coverage-json"})
        record_option->excludes(test_cmd->get_option(other));
    record_option->excludes(prune_flag);
    add_error_format(test_cmd);

    auto add_analysis = [&](CLI::App* sub, AnalysisFlags& flags) {
        sub->add_option("FILE", flags.file, "The scenarios to analyse, with their imports (default: the project's `table`)");
        sub->add_option("--policy", flags.policy, "A policy file instead of the scenarios'");
        sub->add_option("--kb", flags.kb, "A case file instead of the policy's");
        sub->add_option("--catalogue", flags.catalogue, "The catalogue that names behaviour ids (default: the program's only one)");
        sub->add_option("--fix", flags.fixes, "TRAIT=VALUE: keep a trait at this value");
        add_error_format(sub);
    };

    TuneOptions tune_options;
    auto* tune_cmd = app.add_subcommand("tune", "The exact region of characters that give wanted behaviours, or why none can");
    add_analysis(tune_cmd, tune_options.analysis);
    tune_cmd->add_option("--want", tune_options.wants,
                         "SCENARIO=ID (a catalogue behaviour), SCENARIO=TIMELINE (e.g. '2 REM; 3 SNZ ...') or SCENARIO@STEP=BEHAVIOUR");
    tune_cmd->add_option("--format", tune_options.format, "text or json")->check(CLI::IsMember({"text", "json"}));

    LintOptions lint_options;
    auto* lint_cmd = app.add_subcommand("lint", "What a policy never does in its scenarios, its case base's holes and contradictions, characters on a breakpoint");
    add_analysis(lint_cmd, lint_options.analysis);
    lint_cmd->add_option("--distance", lint_options.distance, "L003: a query with no case this near is a coverage hole (default 0.5)");
    lint_cmd->add_option("--margin", lint_options.margin, "L005: a character this near a breakpoint sits on it (default 0.05)");
    lint_cmd->add_option("--format", lint_options.format, "text or json")->check(CLI::IsMember({"text", "json"}));
    lint_cmd->add_option("--allow", lint_options.allow, "CODE: accept every finding of this code (repeatable)");
    lint_cmd->add_option("--deny", lint_options.deny, "CODE: findings of this code are errors, even where the policy allows them (repeatable)");

    SweepOptions sweep_options;
    auto* sweep_cmd = app.add_subcommand("sweep", "The behaviour atlas: the behaviour of every character of a grid in each scenario, as CSV and heat maps");
    add_analysis(sweep_cmd, sweep_options.analysis);
    sweep_cmd->add_option("--step", sweep_options.step, "The grid's step along every trait, e.g. 0.1 (required)");
    sweep_cmd->add_option("--scenario", sweep_options.scenarios, "A scenario to sweep (default: the scenarios of the file's tables, else all)");
    sweep_cmd->add_option("--csv", sweep_options.csv, "Write the atlas as CSV into this file (default: stdout, unless --svg)");
    sweep_cmd->add_option("--svg", sweep_options.svg_dir, "Draw heat maps into this folder, one per scenario and slice");
    sweep_cmd->add_option("--slice", sweep_options.slices, "TRAIT=VALUE: a heat map's slice (default: the last trait at its lowest, middle and highest value)");
    sweep_cmd->add_option("--jobs", sweep_options.jobs, "Threads to use (default 1)");
    sweep_cmd->add_option("--shard", sweep_options.shard, "i/n: only the i-th of n contiguous parts of the grid");
    sweep_cmd->add_flag("--naive", sweep_options.naive, "Run every scenario for every character instead of exploring each once");

    // CLI11 would call an unknown command "a missing subcommand"; name it instead.
    // The command line's own errors come before CLI11 has read --error-format: it is looked for here.
    Common early = common;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--error-format" && i + 1 < argc && std::string_view(argv[i + 1]) == "json") early.error_format = "json";
        if (a == "--error-format=json") early.error_format = "json";
    }
    const std::string usage = "run `ethos --help` for usage";
    if (argc > 1 && argv[1][0] != '-') {
        const std::string command = argv[1];
        const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
        const bool known = std::any_of(subs.begin(), subs.end(), [&](const CLI::App* a) { return a->get_name() == command; });
        if (!known) {
            std::string names;   // in the order they were added: "check, fmt, … and sweep"
            for (std::size_t i = 0; i < subs.size(); ++i)
                names += (i == 0 ? "" : i + 1 == subs.size() ? " and " : ", ") + subs[i]->get_name();
            report_error(early, code::usage, "ethos", fmt::format("unknown command `{}`; the commands are {}", command, names), usage);
            return bad_input;
        }
        // `--steps --format json`: CLI11 would take `--format` as the steps and then complain about
        // `json`. A flag where a value belongs is named as such.
        const CLI::App* sub = app.get_subcommand(command);
        for (int i = 2; i + 1 < argc; ++i) {
            const std::string_view arg = argv[i], next = argv[i + 1];
            if (!arg.starts_with("--") || arg.find('=') != std::string_view::npos || !next.starts_with("--")) continue;
            const CLI::Option* opt = sub->get_option_no_throw(std::string(arg));
            if (opt && opt->get_items_expected_min() > 0) {   // not a flag
                report_error(early, code::usage, std::string(arg), fmt::format("expected a value, got the flag `{}`", next), usage);
                return bad_input;
            }
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        fmt::print("{}", app.help());
        return ok;
    } catch (const CLI::CallForAllHelp&) {
        fmt::print("{}", app.help("", CLI::AppFormatMode::All));
        return ok;
    } catch (const CLI::CallForVersion&) {
        fmt::print("ethos {}\n", ETHOS_VERSION);
        return ok;
    } catch (const CLI::Success&) {
        if (!man_dir.empty()) return write_man_pages(app, man_dir);
        if (where) return run_where(early, *where);
        return ok;
    } catch (const CLI::ParseError& e) {
        report_error(early, code::usage, "ethos", e.what(), usage);
        return bad_input;
    }
    // An empty value (`--steps ''`, `--csv ''`) is a mistake, never "the default".
    for (const CLI::App* sub : app.get_subcommands())
        for (const CLI::Option* opt : sub->get_options())
            if (opt->get_items_expected_min() > 0)   // not a flag
                for (const std::string& value : opt->results())
                    if (value.empty()) {
                        report_error(common, code::usage, opt->get_name(false, true), "expected a value, got an empty one", usage);
                        return bad_input;
                    }
    if (fmt_cmd->parsed())
        return run_fmt(common, files, format_options, fmt_check ? FmtMode::check : fmt_write ? FmtMode::write : fmt_diff ? FmtMode::diff
                                                  : fmt_list ? FmtMode::list : FmtMode::print);
    // The new project's, not the one around the current folder.
    if (init->parsed()) return run_init(common, init_options);

    // Every other command reads programs: the project gives their import path and the defaults.
    int exit = ok;
    const std::optional<Projects> projects = find_projects(common, exit);
    if (!projects) return exit;
    common.import_path = projects->import_path();
    // A missing FILE (`table`) or POLICY (`policy`) is the project's; false when it has none.
    auto need = [&](std::string& file, const char* command, const char* key) {
        if (file.empty())
            if (auto found = default_file(common, *projects, command, key)) file = *found;
        return !file.empty();
    };
    if (check->parsed()) return check_defaults(common, *projects, files) ? run_check(common, files, {deny_warnings, check_quiet, check_policy}) : bad_input;
    if (decide->parsed()) return need(decide_options.policy, "decide", "policy") ? run_decide(common, decide_options) : bad_input;
    if (schema->parsed()) return need(schema_options.policy, "schema", "policy") ? run_schema(common, schema_options) : bad_input;
    if (serve->parsed()) {
        if (serve_options.policies.empty()) {
            std::string policy;
            if (!need(policy, "serve", "policy")) return bad_input;
            serve_options.policies.push_back(policy);
        }
        return run_serve(common, serve_options);
    }
    if (run_cmd->parsed()) {
        run_options.project = projects->here;
        run_options.shipped_dir = projects->shipped_dir;
        return run_run(common, run_options);
    }
    if (table_cmd->parsed()) return need(table_options.file, "table", "table") ? run_table(common, table_options) : bad_input;
    if (tune_cmd->parsed()) return need(tune_options.analysis.file, "tune", "table") ? run_tune(common, tune_options) : bad_input;
    if (sweep_cmd->parsed()) return need(sweep_options.analysis.file, "sweep", "table") ? run_sweep(common, sweep_options) : bad_input;
    if (lint_cmd->parsed()) return need(lint_options.analysis.file, "lint", "table") ? run_lint(common, lint_options) : bad_input;
    if (test_cmd->parsed()) {
        // What the user typed, before the project's defaults fill in the rest: hints repeat it.
        auto quoted = [](const std::string& a) {   // as a POSIX shell reads it back
            const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./:=,@%+-") == std::string::npos;
            if (plain) return a;
            std::string out = "'";
            for (const char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
            return out + "'";
        };
        for (const std::string& p : test_options.paths) test_options.typed += " " + quoted(p);
        for (const auto& [flag, value] : {std::pair{"--golden-dir", &test_options.golden_dir}, std::pair{"--policy", &test_options.policy},
                                          std::pair{"--kb", &test_options.kb}, std::pair{"-k", &test_options.select}})
            if (!value->empty()) test_options.typed += fmt::format(" {} {}", flag, quoted(*value));
        if (!test_options.record.empty()) return run_test(common, test_options);   // reads a log, runs nothing
        if (test_options.prune && test_options.golden_dir.empty() && !projects->here && projects->shipped && projects->shipped->golden) {
            report_error(common, code::file, "ethos test",
                         fmt::format("--prune would remove golden files of the shipped example in {}", projects->shipped->golden->string()),
                         "run it in your own project (docs/projects.md), or name the folder with --golden-dir");
            return bad_input;
        }
        test_options.project_paths = test_options.paths.empty();
        if (const Project* p = projects->active(); p && p->policy) test_options.project_policy = shown(*p->policy);
        if (!test_defaults(common, *projects, test_options)) return bad_input;
        return run_test(common, test_options);
    }
    return run_dump(common, stage, dump_file);
}

}  // namespace ethos::cli
