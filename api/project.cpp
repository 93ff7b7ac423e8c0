// ethos.toml: a project's manifest (docs/projects.md). TOML is read by toml++, built without
// exceptions so that a parse error is a value here, at the third-party edge.
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include "api/pipeline.hpp"
#include "ethos/project.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/read_file.hpp"
#include "grammar/suggest.hpp"

namespace ethos {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t max_manifest_bytes = 64 * 1024;   // a manifest is a few lines

// The byte offset of a toml++ line and column (1-based, columns in code points).
std::uint32_t offset_of(std::string_view text, toml::source_position at) {
    std::size_t offset = 0;
    for (toml::source_index line = 1; line < at.line && offset < text.size(); ++line) {
        const std::size_t eol = text.find('\n', offset);
        if (eol == std::string_view::npos) return static_cast<std::uint32_t>(text.size());
        offset = eol + 1;
    }
    for (toml::source_index column = 1; column < at.column && offset < text.size() && text[offset] != '\n'; ++column) {
        ++offset;
        while (offset < text.size() && (static_cast<unsigned char>(text[offset]) & 0xC0) == 0x80) ++offset;
    }
    return static_cast<std::uint32_t>(std::min(offset, text.size()));
}

// toml++ 3.3.0 (Debian 12) reaches `__builtin_unreachable` (undefined behaviour; UBSan reports it)
// when it asks whether a character outside ASCII between U+00A1 and U+3400 is whitespace, which it
// does wherever whitespace may stand: outside strings and comments, where TOML allows no such
// character anyway, and after a line-ending backslash in a multi-line string, where it is valid.
// The text is scanned for both before toml++ sees it, so that neither reaches it: the first is
// the syntax error it is, the second is refused saying why. The offset and the message, or none.
struct TomlHazard {
    std::uint32_t offset = 0;
    std::string message;
};

std::optional<TomlHazard> toml_hazard(std::string_view t) {
    const auto non_ascii = [&](std::size_t i) { return i < t.size() && static_cast<unsigned char>(t[i]) >= 0x80; };
    const auto at = [&](std::size_t i, std::string_view s) { return t.substr(i, s.size()) == s; };
    const auto blank = [&](std::size_t i) { return i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n'); };
    std::size_t i = 0;
    // The end of a multi-line string that `quotes` opened at i: up to two more quotes are content.
    const auto close_multi = [&](std::string_view quotes) {
        i += 3;
        while (i < t.size() && t[i] == quotes[0]) ++i;
    };
    while (i < t.size()) {
        const char c = t[i];
        if (c == '#') {
            while (i < t.size() && t[i] != '\n') ++i;
        } else if (at(i, "\"\"\"")) {
            for (i += 3; i < t.size() && !at(i, "\"\"\"");) {
                if (t[i] == '\\') {   // an escape, or a line-ending backslash: toml++ tests what follows for whitespace
                    std::size_t j = i + 1;
                    while (blank(j)) ++j;
                    if (non_ascii(j))
                        return TomlHazard{static_cast<std::uint32_t>(j),
                                          "the project file holds what ethos cannot read: a character outside ASCII right after a backslash "
                                          "in a multi-line string, or after the whitespace and line breaks that follow one (toml++ 3.3.0 "
                                          "fails on it); write it as a \\u escape"};
                    i = j == i + 1 ? i + 2 : j;
                } else {
                    ++i;
                }
            }
            if (i < t.size()) close_multi("\"");
        } else if (at(i, "'''")) {
            for (i += 3; i < t.size() && !at(i, "'''"); ++i) {}
            if (i < t.size()) close_multi("'");
        } else if (c == '"' || c == '\'') {
            for (++i; i < t.size() && t[i] != c && t[i] != '\n'; ++i)
                if (c == '"' && t[i] == '\\') ++i;   // an escape: the next character is not the end
            if (i < t.size() && t[i] == c) ++i;
        } else if (non_ascii(i)) {
            return TomlHazard{static_cast<std::uint32_t>(i), "the project file is not valid TOML: a character outside ASCII outside a string or a comment, where TOML "
                                              "allows none"};
        } else {
            ++i;
        }
    }
    return std::nullopt;
}

// Whether `path` lies under `root`, symbolic links resolved (a golden folder linked out of the
// project is outside it).
bool inside(const fs::path& root, const fs::path& path) {
    std::error_code ec;
    const fs::path rel = fs::weakly_canonical(fs::absolute(path, ec), ec).lexically_relative(fs::weakly_canonical(root, ec));
    return !rel.empty() && *rel.begin() != "..";
}

class ManifestReader {
    enum class Kind { file, entry, folder };   // a file; a file or a folder; a folder

public:
    ManifestReader(SourceSet& sources, std::uint32_t file, Diagnostics& diags)
        : sources_(sources), file_(file), diags_(diags) {}

    Range range(const toml::source_region& where) const {
        const std::string_view text = sources_.file(file_).text();
        const std::uint32_t begin = offset_of(text, where.begin);
        std::uint32_t end = where.end ? offset_of(text, where.end) : begin;
        if (end <= begin) end = std::min<std::uint32_t>(begin + 1, static_cast<std::uint32_t>(text.size()));
        return Range{file_, begin, end};
    }

    void read(const toml::table& table, const fs::path& root, Project& out) {
        static const std::vector<std::string> keys = {"name", "policy", "scenarios", "table", "golden", "import_path"};
        for (auto&& [key, node] : table) {
            const std::string name(key.str());
            const Range where = range(key.source());
            if (name == "name") {
                if (auto text = string(node, name)) out.name = *text;
            } else if (name == "policy") {
                out.policy = file(node, name, root);
            } else if (name == "table") {
                out.table = file(node, name, root);
            } else if (name == "golden") {
                out.golden = golden(node, root);
            } else if (name == "scenarios") {
                for (const auto& [path, at] : strings(node, name))
                    if (auto p = existing(path, at, root, Kind::entry)) out.scenarios.push_back(*p);
            } else if (name == "import_path") {
                for (const auto& [path, at] : strings(node, name))
                    if (auto p = existing(path, at, root, Kind::folder)) out.import_path.push_back(*p);
            } else {
                diags_.error("E0801", where, fmt::format("unknown key `{}` in the project file", name),
                             [&] {
                                 std::string hint = did_you_mean(name, keys);
                                 return hint.empty() ? fmt::format("the keys are {}", fmt::format("`{}`", fmt::join(keys, "`, `"))) : hint;
                             }());
            }
        }
    }

private:
    SourceSet& sources_;
    std::uint32_t file_;
    Diagnostics& diags_;

    std::optional<std::string> string(const toml::node& node, const std::string& key) {
        if (const auto* s = node.as_string()) return s->get();
        diags_.error("E0802", range(node.source()), fmt::format("`{}` must be a string", key));
        return std::nullopt;
    }

    // A string or an array of strings, each with its place.
    std::vector<std::pair<std::string, Range>> strings(const toml::node& node, const std::string& key) {
        std::vector<std::pair<std::string, Range>> out;
        if (const auto* s = node.as_string()) {
            out.emplace_back(s->get(), range(node.source()));
            return out;
        }
        const auto* array = node.as_array();
        if (!array) {
            diags_.error("E0802", range(node.source()), fmt::format("`{}` must be a string or an array of strings", key));
            return out;
        }
        for (const toml::node& item : *array) {
            if (const auto* s = item.as_string()) out.emplace_back(s->get(), range(item.source()));
            else diags_.error("E0802", range(item.source()), fmt::format("every item of `{}` must be a string", key));
        }
        return out;
    }

    static fs::path resolved(const std::string& path, const fs::path& root) {
        return (root / fs::path(path)).lexically_normal();
    }

    std::optional<fs::path> existing(const std::string& path, Range at, const fs::path& root, Kind kind) {
        const char* what = kind == Kind::folder ? "folder" : kind == Kind::file ? "file" : "scenario file or folder";
        if (path.empty()) {
            diags_.error("E0802", at, fmt::format("an empty path where a {} was expected", what));
            return std::nullopt;
        }
        const fs::path p = resolved(path, root);
        std::error_code ec;
        if (!fs::exists(p, ec) || (kind == Kind::folder && !fs::is_directory(p, ec))) {
            diags_.error("E0803", at, fmt::format("there is no {} `{}` in the project", what, path),
                         "paths in the project file are relative to the folder that holds it");
            return std::nullopt;
        }
        return p;
    }

    std::optional<fs::path> file(const toml::node& node, const std::string& key, const fs::path& root) {
        auto text = string(node, key);
        if (!text) return std::nullopt;
        const Range at = range(node.source());
        auto p = existing(*text, at, root, Kind::file);
        std::error_code ec;
        if (p && fs::is_directory(*p, ec)) {
            diags_.error("E0803", at, fmt::format("`{}` must name a file; `{}` is a folder", key, *text));
            return std::nullopt;
        }
        return p;
    }

    // The one place the CLI writes by itself (`ethos test --update`): inside the project.
    std::optional<fs::path> golden(const toml::node& node, const fs::path& root) {
        auto text = string(node, "golden");
        if (!text) return std::nullopt;
        const Range at = range(node.source());
        const fs::path p = resolved(*text, root);
        if (text->empty() || !inside(root, p)) {
            diags_.error("E0804", at, fmt::format("the golden folder `{}` is outside the project", *text),
                         "ethos writes golden files only inside the project: name a folder under the one that holds ethos.toml");
            return std::nullopt;
        }
        return p;
    }
};

}  // namespace

std::optional<fs::path> Project::locate(const fs::path& start) {
    std::error_code ec;
    fs::path dir = fs::absolute(start, ec);
    if (ec) return std::nullopt;
    dir = dir.lexically_normal();
    for (;;) {
        const fs::path manifest = dir / file_name;
        // Anything by that name is the project's file: one that cannot be read (a folder, a FIFO,
        // a link to nothing) is then an error that says so, rather than a project not found.
        if (fs::exists(fs::symlink_status(manifest, ec))) return manifest;
        if (!dir.has_relative_path()) return std::nullopt;
        dir = dir.parent_path();
    }
}

bool Project::contains(const fs::path& path) const { return inside(root, path); }

DataSearch DataSearch::from_environment() {
    DataSearch out;
    if (const char* v = std::getenv("ETHOS_DATA_DIR")) out.ethos_data_dir = v;
    if (const char* v = std::getenv("XDG_DATA_DIRS")) out.xdg_data_dirs = v;
    return out;
}

namespace {

// What makes a folder the shipped data: the shipped project's file and its policies.
bool holds_data(const fs::path& dir) {
    std::error_code ec;
    return fs::is_regular_file(dir / Project::file_name, ec) && fs::is_directory(dir / "policies", ec);
}

Loaded<fs::path> data_problem(std::string code, std::string where, std::string message, std::string help) {
    Loaded<fs::path> out;
    SourceSet none;
    Diagnostics diags;
    diags.file_error(std::move(code), std::move(where), std::move(message), std::move(help));
    out.problems = pipeline::problems(diags, none);
    return out;
}

}  // namespace

Loaded<fs::path> find_data_dir(const DataSearch& search) {
    std::vector<std::string> searched;
    auto found = [](const fs::path& dir) {
        Loaded<fs::path> out;
        std::error_code ec;
        out.value = fs::absolute(dir, ec).lexically_normal();
        return out;
    };
    for (const fs::path& dir : search.first) {
        if (holds_data(dir)) return found(dir);
        searched.push_back(dir.string());
    }
    const char* help = "set ETHOS_DATA_DIR to the share/ethos folder of the install, or put the install's share folder in XDG_DATA_DIRS (docs/api.md)";
    if (search.ethos_data_dir && !search.ethos_data_dir->empty()) {
        if (holds_data(*search.ethos_data_dir)) return found(*search.ethos_data_dir);
        std::error_code ec;
        const char* why = !fs::exists(*search.ethos_data_dir, ec)       ? "there is no such folder"
                          : !fs::is_directory(*search.ethos_data_dir, ec) ? "it is not a folder"
                                                                          : "it has no ethos.toml and policies/ folder";
        return data_problem("E0807", "ETHOS_DATA_DIR",
                            fmt::format("ETHOS_DATA_DIR is `{}`, which is not ethos's shipped data (share/ethos): {}", *search.ethos_data_dir, why),
                            "set it to the share/ethos folder of the install, or unset it to search XDG_DATA_DIRS (docs/api.md)");
    }
    searched.push_back("ETHOS_DATA_DIR (not set)");
    const std::string xdg = search.xdg_data_dirs && !search.xdg_data_dirs->empty() ? *search.xdg_data_dirs : "/usr/local/share:/usr/share";
    std::vector<std::string> skipped;
    for (std::size_t begin = 0; begin <= xdg.size();) {
        const std::size_t end = std::min(xdg.find(':', begin), xdg.size());
        const std::string entry = xdg.substr(begin, end - begin);
        begin = end + 1;
        if (entry.empty()) continue;
        const fs::path dir = fs::path(entry) / "ethos";
        if (fs::path(entry).is_relative()) {
            skipped.push_back(entry);
            continue;
        }
        if (holds_data(dir)) return found(dir);
        searched.push_back(dir.string());
    }
    std::string message = fmt::format("cannot find ethos's shipped data (share/ethos); searched {}", fmt::join(searched, ", "));
    if (!search.xdg_data_dirs || search.xdg_data_dirs->empty()) message += " (XDG_DATA_DIRS is not set: its default)";
    if (!skipped.empty()) message += fmt::format("; not searched, being relative: {}", fmt::join(skipped, ", "));
    return data_problem("E0808", "ethos", std::move(message), help);
}

Loaded<Policy> Project::load_policy(LoadOptions options, const DataSearch& data) const {
    Loaded<Policy> out;
    const fs::path manifest = root / file_name;
    if (!policy) {
        SourceSet none;
        Diagnostics diags;
        diags.file_error("E0809", manifest.string(), "the project names no `policy` to load",
                         "name the project's policy file in ethos.toml: `policy = \"facility.policy\"` (docs/projects.md)");
        out.problems = pipeline::problems(diags, none);
        return out;
    }
    Loaded<fs::path> shipped = find_data_dir(data);
    if (!shipped && !shipped.problems.empty() && shipped.problems.front().code == "E0807") {   // a setting that is wrong is never passed over
        out.problems = std::move(shipped.problems);
        return out;
    }
    options.import_path = import_path;
    if (shipped) options.import_path.push_back(*shipped.value);
    out = Policy::load(*policy, options);
    if (out || shipped) return out;
    // Without the shipped data: why, then the imports that would have been found there.
    std::vector<Problem> problems = std::move(shipped.problems);
    const bool unread = std::any_of(out.problems.begin(), out.problems.end(), [](const Problem& p) { return p.code == "E0201"; });
    for (Problem& p : out.problems)
        if (!unread || p.code == "E0201") problems.push_back(std::move(p));
    out.problems = std::move(problems);
    if (unread) out.unlisted = 0;
    return out;
}

Loaded<Project> Project::load(const fs::path& manifest) {
    Loaded<Project> out;
    const std::string shown = manifest.string();
    auto text = read_file(manifest, max_manifest_bytes);
    if (!text) {   // a folder, a FIFO, a link to nothing, too large: said, never passed over
        SourceSet none;
        Diagnostics diags;
        diags.file_error("E0806", shown, "cannot read the project file: " + text.error().message);
        out.problems = pipeline::problems(diags, none);
        return out;
    }

    SourceSet sources;
    Diagnostics diags;
    const std::uint32_t file = sources.add(shown, std::move(text).value());
    ManifestReader reader(sources, file, diags);
    const std::string_view view = sources.file(file).text();
    if (const std::optional<TomlHazard> hazard = toml_hazard(view)) {
        const unsigned char lead = static_cast<unsigned char>(view[hazard->offset]);
        const std::uint32_t width = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
        diags.error("E0800", Range{file, hazard->offset, std::min<std::uint32_t>(hazard->offset + width, static_cast<std::uint32_t>(view.size()))},
                    hazard->message);
        out.problems = pipeline::problems(diags, sources, &out.unlisted);
        return out;
    }
    toml::parse_result parsed = toml::parse(view, shown);
    Project project;
    std::error_code ec;
    project.root = fs::absolute(manifest, ec).parent_path().lexically_normal();
    if (!parsed) {
        const toml::parse_error& error = parsed.error();
        diags.error("E0800", reader.range(error.source()),
                    fmt::format("the project file is not valid TOML: {}", error.description()));
    } else {
        reader.read(parsed.table(), project.root, project);
    }
    out.problems = pipeline::problems(diags, sources, &out.unlisted);
    if (!diags.has_errors()) out.value = std::move(project);
    return out;
}

}  // namespace ethos
