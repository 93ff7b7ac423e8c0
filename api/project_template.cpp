// Project::create: a new project written from a template folder (`ethos init`, docs/projects.md).
// Every file of the template is copied (links followed), `{{name}}` replaced by the project's
// name; nothing that exists is ever overwritten.
#include <fmt/format.h>

#include <algorithm>
#include <system_error>

#include "api/pipeline.hpp"
#include "ethos/project.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/read_file.hpp"
#include "grammar/write_file.hpp"

namespace ethos {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t max_template_bytes = 16u << 20;   // a case base is the largest file

// The name as a TOML basic string's content (the template writes `name = "{{name}}"`).
std::string toml_escaped(std::string_view name) {
    std::string out;
    for (const char c : name) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}

std::string replaced(std::string text, std::string_view value) {
    constexpr std::string_view placeholder = "{{name}}";
    for (std::size_t at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder, at + value.size()))
        text.replace(at, placeholder.size(), value);
    return text;
}

bool empty_or_missing(const fs::path& dir, std::error_code& ec) {
    if (!fs::exists(dir, ec)) return true;
    return fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
}

}  // namespace

Loaded<Project> Project::create(const fs::path& dir, const fs::path& template_dir, std::string name) {
    Loaded<Project> out;
    SourceSet sources;
    Diagnostics diags;
    auto fail = [&](const std::string& where, std::string message, std::string help = {}) {
        diags.file_error("E0805", where, std::move(message), std::move(help));
        out.problems = pipeline::problems(diags, sources);
        return std::move(out);
    };
    const std::string shown = dir.string();
    if (name.empty()) name = dir.lexically_normal().filename().string();
    if (name.empty() || name == "." || name == "..") name = fs::absolute(dir).lexically_normal().filename().string();
    if (name.empty() || std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
        return fail(shown, "the project needs a name without control characters", "give one with --name");
    std::error_code ec;
    if (!empty_or_missing(dir, ec))
        return fail(shown, "this folder exists and is not empty: a new project is written only into a new or empty folder",
                    "choose another folder; nothing was written");
    if (!fs::is_directory(template_dir, ec)) return fail(template_dir.string(), "there is no project template here");

    // Read every file first: a template that cannot be read leaves no half-written project.
    struct File {
        fs::path relative;
        std::string text;
    };
    std::vector<File> files;
    for (auto it = fs::recursive_directory_iterator(template_dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;   // folders are made as their files need them
        auto text = read_file(it->path(), max_template_bytes);
        if (!text) return fail(it->path().string(), "cannot read the project template: " + text.error().message);
        const fs::path relative = it->path().lexically_relative(template_dir);
        const bool toml = relative.extension() == ".toml";
        files.push_back({relative, replaced(std::move(text).value(), toml ? toml_escaped(name) : name)});
    }
    if (ec) return fail(template_dir.string(), "cannot list the project template: " + ec.message());
    if (std::none_of(files.begin(), files.end(), [](const File& f) { return f.relative == file_name; }))
        return fail(template_dir.string(), fmt::format("the project template has no {}", file_name));
    std::sort(files.begin(), files.end(), [](const File& a, const File& b) { return a.relative < b.relative; });

    for (const File& f : files) {
        const fs::path target = dir / f.relative;
        fs::create_directories(target.parent_path(), ec);
        if (ec) return fail(target.parent_path().string(), "cannot create the folder: " + ec.message());
        if (Status written = write_file(target, f.text); !written) return fail(target.string(), "cannot write the file: " + written.error().message);
    }
    return load(dir / file_name);
}

}  // namespace ethos
