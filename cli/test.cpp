// `ethos test [PATH…]`: runs every scenario and table declared in the given files (or the
// .scenario files of the given folders), checks the scenarios' `expect` items, and compares each
// output with its golden file, printing a unified diff when they differ. `--update` rewrites the
// goldens instead: the only way they change. A file that does not load is a test that errs; the
// golden files no test uses are reported (`--prune` removes them); `.decisions` files are decision
// tests (api/decision_tests.hpp); `--coverage` reports what the suite never reached. All of it:
// docs/testing.md.
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>

#include "api/decision_tests.hpp"
#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "cli/diff.hpp"
#include "cli/project.hpp"
#include "cli/session.hpp"
#include "engine/governor/coverage.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/table.hpp"
#include "ethos/json.hpp"
#include "grammar/read_file.hpp"
#include "render/run_text.hpp"
#include "render/table_text.hpp"

namespace ethos::cli {

namespace {

namespace fs = std::filesystem;

struct Tally {
    std::size_t passed = 0, failed = 0, errors = 0, updated = 0;
    std::size_t unwritable = 0;   // goldens --update could not write (said on stderr): bad input, exit 2
};

struct Outcome {
    std::string name, file;
    bool passed = false;
    std::string why;
    bool errored = false;   // the test could not run (its file did not load): a JUnit <error>
};

std::string xml_escaped(std::string_view text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default:
                // XML 1.0 has no other control characters than tab, newline and return.
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') out += "?";
                else out += c;
        }
    }
    return out;
}

// The results as JUnit XML (one testsuite, a testcase per PASS or FAIL line, classname the
// file; a file that did not load is an <error>), which CI systems read.
std::string junit_xml(const std::vector<Outcome>& outcomes, const Tally& tally) {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    const std::string errors = tally.errors ? fmt::format(" errors=\"{}\"", tally.errors) : "";
    out += fmt::format("<testsuites tests=\"{0}\" failures=\"{1}\"{2}>\n  <testsuite name=\"ethos test\" tests=\"{0}\" failures=\"{1}\"{2}>\n",
                       outcomes.size(), tally.failed, errors);
    for (const Outcome& o : outcomes) {
        out += fmt::format("    <testcase classname=\"{}\" name=\"{}\"", xml_escaped(o.file), xml_escaped(o.name));
        if (o.passed) {
            out += "/>\n";
            continue;
        }
        const std::string first = o.why.substr(0, o.why.find('\n'));
        out += fmt::format(">\n      <{0} message=\"{1}\">{2}</{0}>\n    </testcase>\n", o.errored ? "error" : "failure", xml_escaped(first),
                           xml_escaped(o.why));
    }
    return out + "  </testsuite>\n</testsuites>\n";
}

// A golden file's text; none when there is none to read (it is then written, or reported missing).
std::optional<std::string> read_text(const fs::path& p) {
    auto text = read_file(p, 64u << 20);
    if (!text) return std::nullopt;
    return std::move(text).value();
}

// Compares `actual` with the golden file, or rewrites it. Returns whether it passed. `rerun` is
// the command that writes it, as the user typed theirs.
bool golden(const Common& common, const fs::path& path, const std::string& actual, bool update, const std::string& rerun, Tally& tally, std::string& why,
            std::set<fs::path>& used) {
    used.insert(path.lexically_normal());
    const std::optional<std::string> expected = read_text(path);
    if (update) {
        if (expected == actual) return true;
        std::error_code ec;
        fs::create_directories(path.parent_path(), ec);
        if (!write_file(common, path.string(), actual, "--update")) {
            why = fmt::format("cannot write {}", path.string());
            ++tally.unwritable;
            return false;
        }
        ++tally.updated;
        return true;
    }
    if (!expected) {
        why = fmt::format("there is no golden file {}; run `{}` to write it", path.string(), rerun);
        return false;
    }
    why = unified_diff(*expected, actual, path.string(), "actual output");
    return why.empty();
}

// Where a file's goldens live under the golden folder: its path from `base` (else from the
// current folder, else from the root) without its extension. Two files never share a folder.
fs::path golden_key(const std::string& file, const fs::path& base) {
    std::error_code ec;
    const fs::path absolute = fs::absolute(file, ec).lexically_normal();
    auto from = [&](const fs::path& dir) -> std::optional<fs::path> {
        if (dir.empty()) return std::nullopt;
        const fs::path rel = absolute.lexically_relative(dir.lexically_normal());
        if (rel.empty() || *rel.begin() == "..") return std::nullopt;
        return rel;
    };
    fs::path key = from(base).value_or(from(fs::current_path(ec)).value_or(absolute.relative_path()));
    return key.replace_extension();
}

// The problems of a load as the text diagnostics print them, for a FAIL block and the JUnit file.
template <typename T>
std::string problems_text(const Loaded<T>& loaded) {
    std::string out;
    for (const Problem& p : loaded.problems) out += p.text;
    if (loaded.unlisted > 0) out += fmt::format("ethos: {} more diagnostics are not shown\n", loaded.unlisted);
    return out;
}

// `problem` on stderr as every command error is, and as its FAIL block says it.
std::string reported(const Common& common, const decision_tests::Problem& problem) {
    report_error(common, problem.code, problem.where, problem.message, problem.help);
    return fmt::format("{}: error[{}]: {}\n{}", problem.where, problem.code, problem.message, problem.help.empty() ? "" : "  help: " + problem.help + "\n");
}

// The decision test files of the paths: a folder's *.decisions files, sorted, at any depth; a
// file named so.
std::vector<std::string> decision_files(const std::vector<std::string>& paths) {
    std::vector<std::string> out;
    for (const std::string& p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            const std::vector<std::string> found = files_under(p, decision_tests::extension);
            out.insert(out.end(), found.begin(), found.end());
        } else if (fs::path(p).extension() == decision_tests::extension) {
            out.push_back(p);
        }
    }
    return out;
}

// The golden files under `dirs` that no test used: regular .txt files (not links), outside the
// folders of files whose tests did not all run. Sorted.
std::vector<fs::path> unused_goldens(const std::vector<fs::path>& dirs, const std::set<fs::path>& used, const std::vector<fs::path>& unknown) {
    std::set<fs::path> out;
    for (const fs::path& dir : dirs) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) continue;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
            const fs::path file = it->path().lexically_normal();
            if (!it->is_regular_file(ec) || it->is_symlink(ec) || file.extension() != ".txt" || used.count(file)) continue;
            const bool in_unknown = std::any_of(unknown.begin(), unknown.end(), [&](const fs::path& u) {
                const fs::path rel = file.lexically_relative(u);
                return !rel.empty() && *rel.begin() != "..";
            });
            if (!in_unknown) out.insert(file);
        }
    }
    return {out.begin(), out.end()};
}

// Removes `file` and then each folder it leaves empty, up to (not including) `root`.
bool remove_golden(const fs::path& file, const fs::path& root) {
    std::error_code ec;
    if (!fs::remove(file, ec) || ec) return false;
    const fs::path top = root.lexically_normal();
    for (fs::path dir = file.parent_path(); !dir.empty() && dir != top; dir = dir.parent_path()) {
        const fs::path rel = dir.lexically_relative(top);
        if (rel.empty() || *rel.begin() == ".." || !fs::is_empty(dir, ec) || !fs::remove(dir, ec)) break;
    }
    return true;
}

nlohmann::ordered_json coverage_json(const governor::Coverage& coverage) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [kind, name] : {std::pair{governor::Coverage::Kind::rule, "rules"}, std::pair{governor::Coverage::Kind::case_, "cases"},
                                     std::pair{governor::Coverage::Kind::branch, "branches"}}) {
        const std::vector<governor::CoverageItem> items = coverage.items(kind);
        nlohmann::ordered_json unreached = nlohmann::ordered_json::array();
        std::size_t reached = 0;
        for (const governor::CoverageItem& i : items) {
            if (i.reached) {
                ++reached;
                continue;
            }
            nlohmann::ordered_json item = {{"file", shown(i.file)}, {"line", i.line}};
            if (i.column) item["column"] = i.column;
            item["what"] = i.what;
            unreached.push_back(std::move(item));
        }
        out[name] = {{"total", items.size()}, {"reached", reached}, {"unreached", std::move(unreached)}};
    }
    return out;
}

std::string coverage_text(const governor::Coverage& coverage) {
    std::string list;
    std::size_t counts[3][2] = {};
    const char* never[3] = {"never fired", "never retrieved", "never taken"};
    for (int k = 0; k < 3; ++k)
        for (const governor::CoverageItem& i : coverage.items(static_cast<governor::Coverage::Kind>(k))) {
            ++counts[k][1];
            if (i.reached) ++counts[k][0];
            else list += fmt::format("  {}:{}{}: {} {}\n", shown(i.file), i.line, i.column ? fmt::format(":{}", i.column) : "", i.what, never[k]);
        }
    return fmt::format("coverage: {} of {} fired, {} of {} retrieved, {} of {} taken\n{}", counts[0][0], plural(counts[0][1], "rule"), counts[1][0],
                       plural(counts[1][1], "case"), counts[2][0], plural(counts[2][1], "branch", "branches"), list) ;
}

// `--record LOG[:LINE]`: a decision test file of the log's lines, on stdout.
int record(const Common& common, const std::string& spec) {
    std::string log = spec;
    std::optional<std::size_t> line;
    std::error_code ec;
    if (const auto colon = spec.rfind(':'); colon != std::string::npos && !fs::exists(spec, ec)) {
        const std::string number = spec.substr(colon + 1);
        if (number.empty() || number.size() > 9 || number.find_first_not_of("0123456789") != std::string::npos || std::stoul(number) == 0) {
            report_error(common, code::bad_value, "--record " + spec, fmt::format("`{}` is not a line number (1 or more)", number),
                         "give LOG, or LOG:LINE for the log's LINE-th line");
            return bad_input;
        }
        log = spec.substr(0, colon);
        line = std::stoul(number);
    }
    auto text = read_file(log, 256u << 20);
    if (!text) {
        report_error(common, code::file, "--record " + log, fmt::format("cannot read the decision log: {}", text.error().message));
        return bad_input;
    }
    auto recorded = decision_tests::record(log, text.value(), line);
    if (auto* p = std::get_if<decision_tests::Problem>(&recorded)) {
        reported(common, *p);
        return bad_input;
    }
    fmt::print("{}\n", std::get<nlohmann::ordered_json>(recorded).dump(2));
    return ok;
}

}  // namespace

int run_test(const Common& common, const TestOptions& o) {
    if (!o.record.empty()) return record(common, o.record);
    if (o.prune && !o.select.empty()) {
        report_error(common, code::usage, "ethos test --prune", "-k runs only some tests, so which golden files are unused is unknown",
                     "prune without -k");
        return bad_input;
    }
    if (std::error_code ec; fs::exists(o.golden_dir, ec) && !fs::is_directory(o.golden_dir, ec)) {
        report_error(common, code::file, "--golden-dir " + o.golden_dir, "not a directory");
        return bad_input;
    }
    const std::string rerun = "ethos test --update" + o.typed;
    Tally tally;
    std::vector<Outcome> outcomes;
    std::set<fs::path> used;            // every golden file a test compared (or wrote)
    std::vector<fs::path> key_dirs;     // the golden folders of the files run
    std::vector<fs::path> unknown;      // …of the files whose tests did not all run: their goldens are not judged
    governor::Coverage coverage;
    const bool covering = o.coverage || !o.coverage_json.empty();
    std::string file;   // of the tests being run
    auto selected = [&](const std::string& name) { return o.select.empty() || name.find(o.select) != std::string::npos; };
    auto verdict = [&](const std::string& name, bool passed, const std::string& why, bool errored = false) {
        outcomes.push_back({name, file, passed, why, errored});
        if (passed) {
            ++tally.passed;
            if (!o.quiet) fmt::print("PASS {} ({})\n", name, file);
        } else {
            ++(errored ? tally.errors : tally.failed);
            // An error's diagnostics are on stderr already, as --error-format asks.
            if (errored) fmt::print("ERROR {} ({})\n", name, file);
            else fmt::print("FAIL {} ({})\n{}", name, file, why.ends_with('\n') || why.empty() ? why : why + "\n");
        }
    };
    // A path that is neither a file nor a folder errs as a test of its own, as a file that does not load.
    std::vector<std::string> present;
    for (const std::string& p : o.paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec) || fs::is_regular_file(p, ec)) {
            present.push_back(p);
            continue;
        }
        file = p;
        verdict("load", false, reported(common, {code::file, p, "no such file or folder", {}}), true);
    }
    bool ignored = false;
    std::vector<std::string> files;
    for (const std::string& f : scenario_files(common, present, ignored))
        if (fs::path(f).extension() != decision_tests::extension) files.push_back(f);
    for (const std::string& f : files) {
        file = f;
        const fs::path goldens = (fs::path(o.golden_dir) / golden_key(f, o.key_base)).lexically_normal();
        key_dirs.push_back(goldens);
        ScenarioOptions options;
        if (!o.policy.empty()) options.policy = o.policy;
        if (!o.kb.empty()) options.case_base = o.kb;
        options.stdlib = common.stdlib_dir;
        options.import_path = common.import_path;
        options.allow_idle = true;
        Loaded<Scenarios> loaded = Scenarios::load(file, options);
        report(common, loaded);
        if (!loaded) {
            unknown.push_back(goldens);
            verdict("load", false, problems_text(loaded), true);
            continue;
        }
        const auto session = std::make_unique<Session>(std::move(*loaded.value));
        if (!session->governor) continue;   // a world or a catalogue: nothing to run
        governor::CoverageRecorder hits;
        if (covering) session->governor->set_coverage(&hits);
        const governor::Program& program = session->governor->program();
        scenario::Interpreter& interpreter = *session->interpreter;
        for (std::uint32_t s : root_scenarios(*session)) {
            const scenario::ScenarioDesc& sc = session->run.scenarios[s];
            if (!selected(sc.name)) continue;
            auto setup = interpreter.setup(s);
            if (!setup) {
                verdict(sc.name, false, setup.error().message);
                continue;
            }
            const scenario::Trace trace = interpreter.run(setup.value());
            std::string why;
            bool passed = true;
            if (trace.fault) {
                passed = false;
                why += fmt::format("  the run stopped at step {}: {}{}\n", trace.fault->step, trace.fault->message,
                                   trace.fault->located ? " (at " + session->sources().position(trace.fault->where) + ")" : "");
            }
            for (const scenario::ExpectationResult& r : interpreter.expectations(setup.value(), trace)) {
                if (r.passed) continue;
                passed = false;
                why += fmt::format("  {}: expectation failed: `{}`{}\n", session->sources().position(r.range), r.text,
                                   r.detail.empty() ? "" : ": " + r.detail);
            }
            std::string diff;
            if (!golden(common, goldens / (sc.name + ".txt"), render::run_text(trace, program), o.update, rerun, tally, diff, used)) {
                passed = false;
                why += diff;
            }
            verdict(sc.name, passed, why);
        }
        for (std::uint32_t t = 0; t < session->run.tables.size(); ++t) {
            const scenario::TableDesc& table = session->run.tables[t];
            if (table.range.file != 0) continue;   // only the tables the file itself declares
            const fs::path dir = goldens / table.name;
            auto report = scenario::compute_table(session->run, program, *session->interpreter, t,
                                                  [&](const std::string& scenario, const std::string& character,
                                                      const scenario::Trace& trace) {
                const std::string name = fmt::format("{}/{}-{}", table.name, scenario, character);
                if (!selected(name)) return true;
                std::string why;
                const bool passed = golden(common, dir / fmt::format("{}-{}.txt", scenario, character), render::run_text(trace, program),
                                           o.update, rerun, tally, why, used);
                verdict(name, passed, why);
                return true;
            });
            if (!report) {
                report_error(common, code::run, fmt::format("table {}", table.name), report.error().message);
                unknown.push_back(goldens);
                verdict(table.name, false, fmt::format("table {}: error[{}]: {}\n", table.name, code::run, report.error().message), true);
                continue;
            }
            if (!selected(table.name)) continue;
            std::string why;
            const bool passed = golden(common, goldens / (table.name + ".txt"), render::table_text(report.value()), o.update, rerun,
                                       tally, why, used);
            verdict(table.name, passed, why);
        }
        session->governor->set_coverage(nullptr);
        if (covering) coverage.add(session->governor->governor(), hits);
    }
    for (const std::string& f : decision_files(present)) {
        file = f;
        auto text = read_file(f, 64u << 20);
        if (!text) {
            verdict("load", false, reported(common, {"E0904", f, "cannot read the decision test file: " + text.error().message, {}}), true);
            continue;
        }
        auto read = decision_tests::read(f, text.value());
        if (auto* p = std::get_if<decision_tests::Problem>(&read)) {
            verdict("load", false, reported(common, *p), true);
            continue;
        }
        const decision_tests::File& tests = std::get<decision_tests::File>(read);
        const std::string policy_file = !o.policy.empty() ? o.policy : tests.policy ? tests.policy->string() : o.project_policy;
        if (policy_file.empty()) {
            verdict("load", false, reported(common, {"E0936", f, "the file names no \"policy\", and there is no project policy to decide with",
                                                     "name one (\"policy\": a path from the file's folder), or give --policy"}), true);
            continue;
        }
        LoadOptions options;
        if (!tests.governor.empty()) options.governor = tests.governor;
        if (!o.kb.empty()) options.case_base = o.kb;
        options.stdlib = common.stdlib_dir;
        options.import_path = common.import_path;
        const Loaded<Policy> policy = Policy::load(policy_file, options);
        report(common, policy);
        if (!policy) {
            verdict("load", false, problems_text(policy), true);
            continue;
        }
        Decider decider(*policy.value);
        governor::Workspace& workspace = detail::Access::workspace(decider);
        governor::CoverageRecorder hits;
        if (covering) workspace.set_coverage(&hits);
        for (const decision_tests::Test& test : tests.tests) {
            if (!selected(test.name)) continue;
            auto checked = decision_tests::check(tests, test, decider);
            if (auto* p = std::get_if<decision_tests::Problem>(&checked)) {
                verdict(test.name, false, reported(common, *p), true);
                continue;
            }
            std::string why;
            for (const std::string& line : std::get<std::vector<std::string>>(checked)) why += line + "\n";
            verdict(test.name, why.empty(), why);
        }
        workspace.set_coverage(nullptr);
        if (covering) coverage.add(workspace.governor(), hits);
    }
    if (outcomes.empty() && !o.select.empty()) {
        if (!o.junit.empty()) write_file(common, o.junit, junit_xml(outcomes, tally), "--junit");
        report_error(common, code::tests, "ethos test", fmt::format("no test's name contains `{}` (-k)", o.select));
        return bad_input;
    }
    // The golden files no test used: of the whole golden folder when the project's suite ran, else
    // of the folders of the files run. Not judged when -k left tests out.
    std::size_t pruned = 0, unpruned = 0;
    if (o.select.empty()) {
        const std::vector<fs::path> scope = o.project_paths ? std::vector<fs::path>{fs::path(o.golden_dir).lexically_normal()} : key_dirs;
        for (const fs::path& g : unused_goldens(scope, used, unknown)) {
            if (!o.prune) {
                fmt::print("warning: the golden file {} is used by no test; `ethos test --prune{}` removes it\n", g.string(), o.typed);
            } else if (remove_golden(g, o.golden_dir)) {
                fmt::print("removed {}: no test uses it\n", g.string());
                ++pruned;
            } else {
                report_error(common, code::file, g.string(), "cannot remove this unused golden file");
                ++unpruned;
            }
        }
    }
    if (covering) {
        if (o.coverage) fmt::print("{}", coverage_text(coverage));
        if (!o.coverage_json.empty() && !write_file(common, o.coverage_json, coverage_json(coverage).dump(2) + "\n", "--coverage-json")) ++unpruned;
    }
    const bool junit_written = o.junit.empty() || write_file(common, o.junit, junit_xml(outcomes, tally), "--junit");
    std::string line = fmt::format("ethos test: {} passed, {} failed", tally.passed, tally.failed);
    if (tally.errors) line += ", " + plural(tally.errors, "error");
    if (o.update) line += fmt::format("; {} golden files written", tally.updated);
    if (o.prune) line += fmt::format("; {} removed", plural(pruned, "unused golden file"));
    fmt::print("{}\n", line);
    if (tally.unwritable || tally.errors || unpruned || !junit_written) return bad_input;
    return tally.failed ? failed : ok;
}

}  // namespace ethos::cli
