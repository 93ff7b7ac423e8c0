#include "grammar/diagnostic.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tuple>

#include "grammar/code_log.hpp"

namespace ethos {

Diagnostic& Diagnostics::add(Diagnostic d) {
    log_emitted_code(d.code);
    if (d.severity == Severity::error) ++errors_;
    items_.push_back(std::move(d));
    return items_.back();
}

Diagnostic& Diagnostics::error(std::string code, Range range, std::string message, std::string help) {
    return add({std::move(code), Severity::error, range, {}, std::move(message), std::move(help), {}});
}

Diagnostic& Diagnostics::warning(std::string code, Range range, std::string message, std::string help) {
    return add({std::move(code), Severity::warning, range, {}, std::move(message), std::move(help), {}});
}

Diagnostic& Diagnostics::file_error(std::string code, std::string path, std::string message, std::string help) {
    return add({std::move(code), Severity::error, std::nullopt, std::move(path), std::move(message), std::move(help), {}});
}

std::vector<Diagnostic> Diagnostics::sorted(const SourceSet& sources) const {
    std::vector<Diagnostic> out = items_;
    auto key = [&](const Diagnostic& d) {
        return std::make_tuple(d.range ? 1 : 0, d.range ? sources.file(d.range->file).path() : d.path,
                               d.range ? d.range->begin : 0u);
    };
    std::stable_sort(out.begin(), out.end(), [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
    auto same = [&](const Diagnostic& a, const Diagnostic& b) {
        return key(a) == key(b) && a.code == b.code && a.message == b.message;
    };
    out.erase(std::unique(out.begin(), out.end(), same), out.end());
    return out;
}

namespace {

const char* severity_name(Severity s) { return s == Severity::error ? "error" : "warning"; }

std::string location(const std::optional<Range>& range, const std::string& path, const SourceSet& sources) {
    if (!range) return path;
    const SourceFile& f = sources.file(range->file);
    const LineCol lc = f.line_col(range->begin);
    return fmt::format("{}:{}:{}", f.path(), lc.line, lc.column);
}

// One display column per code point of a source line. Control characters and bytes that are not
// UTF-8 are shown as U+FFFD, so a hostile line cannot disturb the terminal or the caret; stray
// continuation bytes take no column, as in SourceFile::line_col.
std::vector<std::string> display_cells(std::string_view raw) {
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < raw.size();) {
        const auto c = static_cast<unsigned char>(raw[i]);
        if ((c & 0xC0) == 0x80) {
            ++i;
            continue;
        }
        const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = len != 0 && i + len <= raw.size();
        for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(raw[i + k]) & 0xC0) == 0x80;
        if (!ok) {
            cells.emplace_back("\uFFFD");
            ++i;
        } else if (c == '\t') {
            cells.emplace_back(" ");
            ++i;
        } else if (c < 0x20 || c == 0x7F) {
            cells.emplace_back("\uFFFD");
            ++i;
        } else {
            cells.emplace_back(raw.substr(i, len));
            i += len;
        }
    }
    return cells;
}

// The source line and a caret line under the range (clipped to the first line of the range). A
// very long line (minified or hostile input) is shown as a window around the caret, marked `…`.
std::string snippet(Range range, const SourceSet& sources) {
    const SourceFile& f = sources.file(range.file);
    const LineCol begin = f.line_col(range.begin);
    const LineCol end = f.line_col(range.end);
    const std::vector<std::string> cells = display_cells(f.line_text(begin.line));
    const std::size_t col = begin.column - 1;
    std::size_t width = 1;
    if (end.line == begin.line && end.column > begin.column) width = end.column - begin.column;
    else if (end.line != begin.line && cells.size() > col) width = cells.size() - col;
    constexpr std::size_t window = 100;
    std::size_t from = 0, to = cells.size();
    if (cells.size() > window) {
        from = col > window / 2 ? col - window / 2 : 0;
        to = std::min(cells.size(), from + window);
    }
    std::string line = from > 0 ? "…" : "";
    for (std::size_t i = from; i < to; ++i) line += cells[i];
    if (to < cells.size()) line += "…";
    const std::size_t caret_at = col - from + (from > 0 ? 1 : 0);
    const std::size_t room = (to > col ? to - col : 0) + (to < cells.size() ? 0 : 1);
    width = std::max<std::size_t>(1, std::min(width, room));
    const std::string gutter = fmt::format("{:>5}", begin.line);
    return fmt::format("{} | {}\n{} | {}{}\n", gutter, line, std::string(gutter.size(), ' '), std::string(caret_at, ' '),
                       std::string(width, '^'));
}

}  // namespace

std::string render_text(const Diagnostic& d, const SourceSet& sources) {
    std::string out = fmt::format("{}: {}[{}]: {}\n", location(d.range, d.path, sources), severity_name(d.severity),
                                  d.code, d.message);
    if (d.range) out += snippet(*d.range, sources);
    if (!d.help.empty()) out += fmt::format("  help: {}\n", d.help);
    for (const Note& n : d.notes) {
        out += fmt::format("{}: note: {}\n", location(n.range, {}, sources), n.message);
        out += snippet(n.range, sources);
    }
    return out;
}

namespace {

Place place_of(Range r, const SourceSet& sources) {
    const SourceFile& f = sources.file(r.file);
    const LineCol b = f.line_col(r.begin), e = f.line_col(r.end);
    return Place{f.path(), b.line, b.column, e.line, e.column};
}

}  // namespace

Problem to_problem(const Diagnostic& d, const SourceSet& sources) {
    Problem p{d.severity, d.code, Place{d.path}, d.message, d.help, {}, render_text(d, sources)};
    if (d.range) p.at = place_of(*d.range, sources);
    for (const Note& n : d.notes) p.notes.push_back({place_of(n.range, sources), n.message});
    return p;
}

std::string render_json(const std::vector<Problem>& problems) {
    auto place = [](nlohmann::ordered_json& j, const Place& at) {
        j["file"] = at.file;
        if (at.line == 0) return;   // no text involved: a file that cannot be read
        j["line"] = at.line;
        j["column"] = at.column;
        j["end_line"] = at.end_line;
        j["end_column"] = at.end_column;
    };
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const Problem& p : problems) {
        nlohmann::ordered_json j;
        j["code"] = p.code;
        j["severity"] = severity_name(p.severity);
        place(j, p.at);
        j["message"] = p.message;
        if (!p.help.empty()) j["help"] = p.help;
        if (!p.notes.empty()) {
            j["notes"] = nlohmann::ordered_json::array();
            for (const Problem::Note& n : p.notes) {
                nlohmann::ordered_json jn;
                place(jn, n.at);
                jn["message"] = n.message;
                j["notes"].push_back(jn);
            }
        }
        all.push_back(j);
    }
    // A file name need not be UTF-8 (and a message quotes it): its bad bytes become U+FFFD.
    return all.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string render_json(const std::vector<Diagnostic>& ds, const SourceSet& sources) {
    std::vector<Problem> problems;
    for (const Diagnostic& d : ds) problems.push_back(to_problem(d, sources));
    return render_json(problems);
}

}  // namespace ethos
