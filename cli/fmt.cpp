// `ethos fmt [--check|--write|--diff|--list] [FILE…]`: the canonical layout. The result is parsed
// again and must give the same tree as the original, or nothing is written. With no FILE, the
// project's .policy and .scenario files (cli/project.hpp).
#include <sstream>

#include "cli/commands.hpp"
#include "cli/diff.hpp"
#include "cli/project.hpp"
#include "cli/report.hpp"
#include "grammar/formatter.hpp"
#include "grammar/parser.hpp"
#include "grammar/read_file.hpp"
#include "grammar/write_file.hpp"

namespace ethos::cli {
namespace {

bool read(const std::string& path, std::string& text, Diagnostics& diags) {
    auto read = read_file(path, max_file_bytes, Streams::allowed);   // as `check` reads a file it is given
    if (!read) {
        diags.file_error("E0200", path, fmt::format("cannot read `{}`: {}", path, read.error().message));
        return false;
    }
    text = std::move(read).value();
    return true;
}

}  // namespace

int run_fmt(const Common& common, const std::vector<std::string>& given, const FormatOptions& options, FmtMode mode) {
    std::vector<std::string> files = given;
    if (files.empty()) {
        int exit = ok;
        const std::optional<Projects> projects = find_projects(common, exit);
        if (!projects) return exit;
        if (!fmt_defaults(common, *projects, files)) return bad_input;
    }
    SourceSet sources;
    Diagnostics diags;
    int status = ok;
    for (const std::string& path : files) {
        std::string text;
        if (!read(path, text, diags)) continue;
        const std::uint32_t file = sources.add(path, text);
        auto module = parse_module(sources, file, diags);
        if (!module) continue;
        const std::string formatted = format_module(*module, sources, options);
        // Formatting must never change meaning: the re-parsed tree is the same.
        Diagnostics again;
        const std::uint32_t check_file = sources.add(path + " (formatted)", formatted);
        auto reparsed = parse_module(sources, check_file, again);
        if (!reparsed || dump_ast(*reparsed, sources, false) != dump_ast(*module, sources, false)) {
            fmt::print(stderr, "ethos: internal error: formatting `{}` would change its meaning; nothing was written\n", path);
            return internal;
        }
        const bool changes = formatted != text;
        if (mode == FmtMode::check && changes) {
            fmt::print(stderr, "{}: not formatted (run `ethos fmt --write {}`)\n", path, path);
            status = failed;
        } else if (mode == FmtMode::diff && changes) {
            fmt::print("{}", unified_diff(text, formatted, path, path + " (formatted)"));
            status = failed;
        } else if (mode == FmtMode::list && changes) {
            fmt::print("{}\n", path);
            status = failed;
        } else if (mode == FmtMode::write) {
            if (formatted != text) {
                if (Status written = write_file(path, formatted); !written) {
                    report_error(common, code::file, "ethos", fmt::format("cannot write `{}`: {}", path, written.error().message));
                    return bad_input;
                }
            }
        } else if (mode == FmtMode::print) {
            fmt::print("{}", formatted);
        }
    }
    const auto [errors, warnings] = report(common, diags, sources);
    (void)warnings;
    return errors > 0 ? bad_input : status;
}

}  // namespace ethos::cli
