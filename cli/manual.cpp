// ethos(1) and ethos-COMMAND(1) (cli/manual.hpp): the synopsis, arguments and options come from
// the CLI11 definition of cli/app.cpp; what each command is for, and where the documentation
// says more, from the table below, the one place that describes a command in more than a line.
#include "cli/manual.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "grammar/write_file.hpp"

#ifndef ETHOS_VERSION
#define ETHOS_VERSION "0.0.0"
#endif

namespace ethos::cli {
namespace {

struct Page {
    std::string_view command;
    std::string_view description;   // a paragraph: what the command does, for whom
    std::string_view doc;           // the page of share/doc/ethos that says more
};

// A command without a row here still gets its page, from its one-line help alone.
constexpr Page pages[] = {
    {"check", "Parses and checks each FILE with everything it imports, and the case base of each policy against the policy, and prints every problem with its code, file, line and column. With no FILE it checks the project's policy, table and scenarios.", "language.md"},
    {"init", "Writes a care home's own project into DIR, a new or empty folder: an ethos.toml, a policy with the home's characters and case base, a table of the paper's six cases, a scenario of its own, and the golden files of its tests, so that check, test, lint and fmt --check pass in it at once. The paper's dilemma and its scenarios are not copied: they are found by name in the shipped data.", "projects.md"},
    {"fmt", "Prints each FILE in the canonical layout, or checks (--check), rewrites (--write), diffs (--diff) or lists (--list) them. With no FILE it works on every .policy and .scenario file of the project that contains the current folder, its golden folder left out. Formatting never changes meaning: the result is parsed again and must give the same tree.", "language.md"},
    {"dump", "Prints the program of FILE after one stage of the pipeline: the syntax tree, the checked program, or the evaluation graph. A tool for those who work on ethos or debug a policy.", "architecture.md"},
    {"decide", "Asks the policy's governor for one decision: the character, the candidate behaviours and what the robot knows (the blackboard) are read as JSON, and the decision is printed with every candidate's rules broken, utilities, expert opinion and explanation, as text or JSON.", "api.md"},
    {"schema", "Prints the JSON Schema (2020-12) of the decision requests the policy accepts, as ethos decide and ethos serve read them.", "serve.md"},
    {"serve", "Keeps policies loaded and answers JSON-RPC 2.0 requests, one per line, on stdio, a Unix-domain socket or a TCP port of the loopback interface: decisions, schemas and reloads, for a robot's software stack.", "serve.md"},
    {"run", "Runs a scenario: the simulated world and the robot step by step, the governor deciding at each decision point. Prints the timeline and every decision's explanations, as text or JSON, and can draw the timeline as an SVG.", "language.md"},
    {"table", "Runs every scenario of a table with each of its characters and prints the behaviour of each run, as the paper's Table 1 does; with no FILE, the project's table. --baseline compares it with a table kept earlier.", "tuning.md"},
    {"test", "Runs scenarios and tables, checks their expectations, and compares every output with its golden file; with no PATH, the project's scenarios and goldens. --update rewrites the golden files, --junit writes a report for CI.", "projects.md"},
    {"tune", "Finds the exact region of characters that give the wanted behaviours in the scenarios, or says why none can, by exploring every threshold comparison the governor makes.", "tuning.md"},
    {"lint", "Explores every scenario over all characters and reports what the policy never does: rules that never fire, behaviours never recommended, queries far from every case, contradictory cases, case values no query has and characters on a breakpoint. Findings the policy allows with a reason are counted, not reported.", "tuning.md"},
    {"sweep", "Computes the behaviour atlas: the behaviour of every character of a grid in each scenario, written as CSV and drawn as heat maps.", "tuning.md"},
};

const Page* page_of(std::string_view command) {
    for (const Page& p : pages)
        if (p.command == command) return &p;
    return nullptr;
}

// Text as roff reads it: backslashes and hyphens escaped, a character outside ASCII as \[uXXXX],
// a line that would start with a control character guarded.
std::string roff(std::string_view text) {
    std::string out;
    if (!text.empty() && (text.front() == '.' || text.front() == '\'')) out += "\\&";
    for (std::size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c < 0x80) {
            if (c == '\\') out += "\\e";
            else if (c == '-') out += "\\-";
            else if (c == '\n') out += ' ';
            else out += static_cast<char>(c);
            ++i;
            continue;
        }
        const std::size_t n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
        std::uint32_t cp = n == 1 ? c : c & (0xFF >> (n + 1));
        for (std::size_t k = 1; k < n && i + k < text.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
        out += fmt::format("\\[u{:04X}]", cp);
        i += n;
    }
    return out;
}

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
    return out;
}

std::string header(std::string_view name, std::string_view summary) {
    return fmt::format(".TH {} 1 \"\" \"ethos {}\" \"ethos manual\"\n.SH NAME\n{} \\- {}\n", upper(name), ETHOS_VERSION, roff(name), roff(summary));
}

constexpr std::string_view exit_status =
    ".SH EXIT STATUS\n"
    ".TP\n0\nSuccess.\n"
    ".TP\n1\nA check, a test or a comparison failed (a file not formatted, a golden that differs, a lint finding).\n"
    ".TP\n2\nBad input or usage: the error names the file, line and column, or the flag.\n"
    ".TP\n3\nAn internal error of ethos.\n";

std::string see_also(std::string_view doc) {
    std::string out = ".SH SEE ALSO\n.BR ethos (1)\n";
    if (!doc.empty())
        out += fmt::format(".PP\nThe documentation installed with ethos, in the folder that \\fBethos \\-\\-doc\\-dir\\fR prints: \\fI{}\\fR "
                           "and \\fIdiagnostics.md\\fR, which lists every diagnostic code.\n",
                           roff(doc));
    return out;
}

// `-q, --quiet` or `--format TEXT:{text,json}`, bold names and an italic value.
std::string option_line(const CLI::Option& o) {
    std::vector<std::string> names;
    for (const std::string& s : o.get_snames()) names.push_back("\\fB\\-" + roff(s) + "\\fR");
    for (const std::string& l : o.get_lnames()) names.push_back("\\fB\\-\\-" + roff(l) + "\\fR");
    std::string line;
    for (std::size_t i = 0; i < names.size(); ++i) line += (i ? ", " : "") + names[i];
    if (o.get_items_expected_max() > 0) line += " \\fI" + roff(o.get_type_name()) + "\\fR";
    return line;
}

std::string command_page(const CLI::App& sub) {
    const std::string name = "ethos-" + sub.get_name();
    const Page* page = page_of(sub.get_name());
    std::string out = header(name, sub.get_description());
    const std::vector<const CLI::Option*> options = sub.get_options([](const CLI::Option* o) { return !o->get_group().empty(); });
    std::string synopsis = fmt::format(".SH SYNOPSIS\n.B ethos {}\n[\\fIOPTIONS\\fR]", roff(sub.get_name()));
    for (const CLI::Option* o : options) {
        if (!o->get_positional()) continue;
        const std::string arg = "\\fI" + roff(o->get_name(true)) + "\\fR" + (o->get_items_expected_max() > 1 ? "..." : "");
        synopsis += o->get_required() ? " " + arg : " [" + arg + "]";
    }
    out += synopsis + "\n.SH DESCRIPTION\n" + roff(page ? page->description : sub.get_description()) + "\n";
    std::string positionals, flags;
    for (const CLI::Option* o : options) {
        if (o->get_positional())
            positionals += fmt::format(".TP\n\\fI{}\\fR\n{}\n", roff(o->get_name(true)), roff(o->get_description()));
        else
            flags += fmt::format(".TP\n{}\n{}\n", option_line(*o), roff(o->get_description()));
    }
    if (!positionals.empty()) out += ".SH ARGUMENTS\n" + positionals;
    if (!flags.empty()) out += ".SH OPTIONS\n" + flags;
    return out + std::string(exit_status) + see_also(page ? page->doc : "");
}

std::string main_page(const CLI::App& app, const std::vector<const CLI::App*>& subs) {
    std::string out = header("ethos", "an ethical governor for care robots, tuned by character and knowledge base");
    out += ".SH SYNOPSIS\n.B ethos\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR] [\\fIARGUMENTS\\fR]\n.br\n"
           ".B ethos\n\\-\\-data\\-dir | \\-\\-doc\\-dir | \\-\\-version | \\-\\-help\n";
    out += ".SH DESCRIPTION\n"
           "ethos is the policy language, governor and tools of an ethical governor for care robots "
           "(Ramanayake & Nallur, \\(lqVirtue Ethics For Ethically Tunable Robotic Assistants\\(rq): a policy of "
           "rules, stakeholder values, an expert case base and characters decides, at each decision point of "
           "a robot, which of its candidate behaviours to execute, and explains why. A care home keeps its "
           "policy in a project (\\fBethos init\\fR), where the commands need no arguments.\n";
    out += ".SH COMMANDS\nEach command has its own page, \\fBethos\\-\\fR\\fICOMMAND\\fR(1).\n";
    for (const CLI::App* sub : subs) out += fmt::format(".TP\n.BR ethos\\-{} (1)\n{}\n", roff(sub->get_name()), roff(sub->get_description()));
    out += ".SH OPTIONS\n";
    for (const CLI::Option* o : app.get_options([](const CLI::Option* o) { return !o->get_group().empty(); }))
        out += fmt::format(".TP\n{}\n{}\n", option_line(*o), roff(o->get_description()));
    out += ".SH ENVIRONMENT\n"
           ".TP\n.B ETHOS_DATA_DIR\n"
           "The folder of the shipped data (\\fIshare/ethos\\fR), when it is not beside the binary: looked at after "
           "\\fI../share/ethos\\fR beside \\fBethos\\fR and before \\fBXDG_DATA_DIRS\\fR.\n"
           ".TP\n.B XDG_DATA_DIRS\n"
           "Folders searched, in order, for \\fIethos/\\fR, the shipped data, last (default "
           "\\fI/usr/local/share:/usr/share\\fR). A program that embeds ethos searches the same way.\n"
           ".TP\n.B ETHOS_STDLIB\n"
           "A folder whose .policy files replace the standard library built into ethos.\n";
    out += ".SH FILES\n"
           ".TP\n.I ethos.toml\n"
           "A project's file, in the current folder or one above it: its policy, scenarios, table, golden files and import path.\n"
           ".TP\n.I share/ethos\n"
           "The shipped data: the standard library, the paper's dilemma, the facility policy and its case base, "
           "the paper's scenarios and their golden files, and the template of \\fBethos init\\fR (\\fBethos \\-\\-data\\-dir\\fR).\n"
           ".TP\n.I share/doc/ethos\n"
           "The documentation: the language, projects, tuning, serving, the C++ API and every diagnostic code "
           "(\\fBethos \\-\\-doc\\-dir\\fR).\n";
    return out + std::string(exit_status) + ".SH SEE ALSO\n" + [&] {
        std::string list;
        for (std::size_t i = 0; i < subs.size(); ++i)
            list += fmt::format(".BR ethos\\-{} (1){}\n", roff(subs[i]->get_name()), i + 1 < subs.size() ? "," : "");
        return list;
    }();
}

}  // namespace

int write_man_pages(const CLI::App& app, const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::vector<const CLI::App*> subs = app.get_subcommands([](const CLI::App*) { return true; });
    std::vector<std::pair<std::string, std::string>> files = {{"ethos.1", main_page(app, subs)}};
    for (const CLI::App* sub : subs) files.emplace_back("ethos-" + sub->get_name() + ".1", command_page(*sub));
    for (const auto& [file, text] : files) {
        const std::filesystem::path path = std::filesystem::path(dir) / file;
        if (Status written = write_file(path, text); !written) {
            fmt::print(stderr, "ethos: cannot write {}: {}\n", path.string(), written.error().message);
            return 2;
        }
    }
    return 0;
}

}  // namespace ethos::cli
