// `ethos test [PATH…]`: runs every scenario and table declared in the given files (or the
// .scenario files of the given folders), checks the scenarios' `expect` items, and compares each
// output with its golden file, printing a unified diff when they differ. `--update` rewrites the
// goldens instead: the only way they change.
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "cli/diff.hpp"
#include "cli/project.hpp"
#include "cli/session.hpp"
#include "engine/scenario/interpreter.hpp"
#include "engine/scenario/table.hpp"
#include "grammar/read_file.hpp"
#include "render/run_text.hpp"
#include "render/table_text.hpp"

namespace ethos::cli {

namespace {

namespace fs = std::filesystem;

struct Tally {
    std::size_t passed = 0, failed = 0, updated = 0;
    std::size_t unwritable = 0;   // goldens --update could not write (said on stderr): bad input, exit 2
};

struct Outcome {
    std::string name, file;
    bool passed = false;
    std::string why;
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
// file), which CI systems read.
std::string junit_xml(const std::vector<Outcome>& outcomes, const Tally& tally) {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += fmt::format("<testsuites tests=\"{0}\" failures=\"{1}\">\n  <testsuite name=\"ethos test\" tests=\"{0}\" failures=\"{1}\">\n",
                       outcomes.size(), tally.failed);
    for (const Outcome& o : outcomes) {
        out += fmt::format("    <testcase classname=\"{}\" name=\"{}\"", xml_escaped(o.file), xml_escaped(o.name));
        if (o.passed) {
            out += "/>\n";
            continue;
        }
        const std::string first = o.why.substr(0, o.why.find('\n'));
        out += fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n", xml_escaped(first), xml_escaped(o.why));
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
bool golden(const Common& common, const fs::path& path, const std::string& actual, bool update, const std::string& rerun, Tally& tally, std::string& why) {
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

}  // namespace

int run_test(const Common& common, const TestOptions& o) {
    bool bad = false;
    const std::vector<std::string> files = scenario_files(common, o.paths, bad);
    if (bad) return bad_input;
    if (std::error_code ec; fs::exists(o.golden_dir, ec) && !fs::is_directory(o.golden_dir, ec)) {
        report_error(common, code::file, "--golden-dir " + o.golden_dir, "not a directory");
        return bad_input;
    }
    const std::string rerun = "ethos test --update" + o.typed;
    Tally tally;
    std::vector<Outcome> outcomes;
    std::string file;   // of the tests being run
    auto selected = [&](const std::string& name) { return o.select.empty() || name.find(o.select) != std::string::npos; };
    auto verdict = [&](const std::string& name, bool passed, const std::string& why) {
        outcomes.push_back({name, file, passed, why});
        if (passed) {
            ++tally.passed;
            if (!o.quiet) fmt::print("PASS {} ({})\n", name, file);
        } else {
            ++tally.failed;
            fmt::print("FAIL {} ({})\n{}", name, file, why.ends_with('\n') || why.empty() ? why : why + "\n");
        }
    };
    for (const std::string& f : files) {
        file = f;
        const fs::path goldens = fs::path(o.golden_dir) / golden_key(f, o.key_base);
        int exit = ok;
        auto session = open_session(common, {file, o.policy, o.kb, true}, exit);
        if (!session) return exit;
        if (!session->governor) continue;   // a world or a catalogue: nothing to run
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
            if (!golden(common, goldens / (sc.name + ".txt"), render::run_text(trace, program), o.update, rerun, tally, diff)) {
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
                                           o.update, rerun, tally, why);
                verdict(name, passed, why);
                return true;
            });
            if (!report) {
                report_error(common, code::run, fmt::format("table {}", table.name), report.error().message);
                return bad_input;
            }
            if (!selected(table.name)) continue;
            std::string why;
            const bool passed = golden(common, goldens / (table.name + ".txt"), render::table_text(report.value()), o.update, rerun,
                                       tally, why);
            verdict(table.name, passed, why);
        }
    }
    if (!o.junit.empty() && !write_file(common, o.junit, junit_xml(outcomes, tally), "--junit")) return bad_input;
    if (outcomes.empty() && !o.select.empty()) {
        report_error(common, code::tests, "ethos test", fmt::format("no test's name contains `{}` (-k)", o.select));
        return bad_input;
    }
    if (o.update) fmt::print("ethos test: {} passed, {} failed; {} golden files written\n", tally.passed, tally.failed, tally.updated);
    else fmt::print("ethos test: {} passed, {} failed\n", tally.passed, tally.failed);
    return tally.unwritable ? bad_input : tally.failed ? failed : ok;
}

}  // namespace ethos::cli
