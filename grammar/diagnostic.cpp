#include "grammar/diagnostic.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tuple>

namespace ethos {

Diagnostic& Diagnostics::add(Diagnostic d) {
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
    if (out.size() > max_reported) out.resize(max_reported);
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

// The source line and a caret line under the range (clipped to the first line of the range).
std::string snippet(Range range, const SourceSet& sources) {
    const SourceFile& f = sources.file(range.file);
    const LineCol begin = f.line_col(range.begin);
    const LineCol end = f.line_col(range.end);
    std::string line;
    std::string_view raw = f.line_text(begin.line);
    // A very long line (minified or hostile input) is shown as a window around the column.
    constexpr std::uint32_t window = 100;
    std::uint32_t shift = 0;
    if (raw.size() > 2 * window && begin.column > window / 2) {
        const std::uint32_t from = range.begin - (f.line_col(range.begin).column - 1);  // byte offset of line start
        std::uint32_t start = range.begin - window / 2;
        while (start > from && (static_cast<unsigned char>(f.text()[start]) & 0xC0) == 0x80) --start;
        shift = f.line_col(start).column - 1;
        raw = f.text().substr(start, std::min<std::size_t>(window, f.text().size() - start));
        const auto eol = raw.find_first_of("\r\n");
        if (eol != std::string_view::npos) raw = raw.substr(0, eol);
    } else if (raw.size() > 2 * window) {
        raw = raw.substr(0, window);
    }
    for (char c : raw) line += (c == '\t') ? ' ' : c;
    std::size_t line_chars = 0;
    for (char c : line) line_chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    std::size_t width = 1;
    if (end.line == begin.line && end.column > begin.column) width = end.column - begin.column;
    else if (end.line != begin.line && line_chars + 1 > begin.column) width = line_chars + 1 - begin.column;
    const std::string gutter = fmt::format("{:>5}", begin.line);
    width = std::min<std::size_t>(width, line_chars + 1 > begin.column - shift ? line_chars + 1 - (begin.column - shift) : 1);
    return fmt::format("{} | {}\n{} | {}{}\n", gutter, line, std::string(gutter.size(), ' '),
                       std::string(begin.column - 1 - shift, ' '), std::string(width, '^'));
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

std::string render_json(const std::vector<Diagnostic>& ds, const SourceSet& sources) {
    auto place = [&](nlohmann::ordered_json& j, const std::optional<Range>& range, const std::string& path) {
        if (!range) {
            j["file"] = path;
            return;
        }
        const SourceFile& f = sources.file(range->file);
        const LineCol b = f.line_col(range->begin), e = f.line_col(range->end);
        j["file"] = f.path();
        j["line"] = b.line;
        j["column"] = b.column;
        j["end_line"] = e.line;
        j["end_column"] = e.column;
    };
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const Diagnostic& d : ds) {
        nlohmann::ordered_json j;
        j["code"] = d.code;
        j["severity"] = severity_name(d.severity);
        place(j, d.range, d.path);
        j["message"] = d.message;
        if (!d.help.empty()) j["help"] = d.help;
        if (!d.notes.empty()) {
            j["notes"] = nlohmann::ordered_json::array();
            for (const Note& n : d.notes) {
                nlohmann::ordered_json jn;
                place(jn, n.range, {});
                jn["message"] = n.message;
                j["notes"].push_back(jn);
            }
        }
        all.push_back(j);
    }
    return all.dump(2) + "\n";
}

}  // namespace ethos
