// Loading a program: the root file, its imports (relative files and `std.` modules) and the policy
// files that scenarios name. Each file is read and parsed once, however often it is imported.
#include <fmt/format.h>

#include <algorithm>
#include <fmt/ranges.h>
#include <fstream>
#include <system_error>

#include "engine/checker/program.hpp"
#include "engine/checker/stdlib.hpp"
#include "grammar/parser.hpp"
#include "grammar/read_file.hpp"

namespace ethos::check {
namespace fs = std::filesystem;

namespace {

// An import must name a regular file (a device or a pipe could block or never end); a root file
// named on the command line may be a pipe (`ethos check /dev/stdin`).
std::optional<std::string> read_source(const fs::path& path, std::string& why, bool regular_only) {
    auto text = read_file(path, max_file_bytes, regular_only ? Streams::refused : Streams::allowed);
    if (!text) {
        why = text.error().message;
        return std::nullopt;
    }
    return std::move(text).value();
}

// `std.compat.python` for the standard library's file compat/python.policy.
std::string std_module_name(const fs::path& relative) {
    // Appended piece by piece: `operator+` on temporaries makes g++ 12 at -O3 report a false -Wrestrict.
    std::string out = "std";
    for (const fs::path& part : relative.parent_path()) {
        out += '.';
        out += part.string();
    }
    out += '.';
    out += relative.stem().string();
    return out;
}

// The modules beside a missing one (`std.compat.x` → those of std.compat), or, when its package
// has none, those at the top of the library: what a reader most likely meant.
std::vector<std::string> siblings(const std::vector<std::string>& modules, const std::string& missing) {
    const auto in_package = [&](const std::string& package) {
        std::vector<std::string> out;
        for (const std::string& m : modules)
            if (m.starts_with(package) && (package.empty() || m.find('.', package.size()) == std::string::npos)) out.push_back(m);
        std::sort(out.begin(), out.end());
        return out;
    };
    std::vector<std::string> out = in_package(missing.substr(0, missing.rfind('.') + 1));
    if (out.empty()) out = in_package("std.");
    if (out.empty()) out = in_package("");   // a library of packages only
    return out;
}

class Loader {
public:
    Loader(SourceSet& sources, const LoadOptions& options, Diagnostics& diags)
        : sources_(sources), options_(options), diags_(diags) {}

    Program run(const std::string& root_path) {
        std::string why;
        auto text = read(root_path, why, options_.root_regular_only);
        if (!text) {
            diags_.file_error("E0200", root_path, fmt::format("cannot read `{}`: {}", root_path, why));
            return std::move(program_);
        }
        load(root_path, std::move(*text), false);
        return std::move(program_);
    }

private:
    SourceSet& sources_;
    const LoadOptions& options_;
    Diagnostics& diags_;
    Program program_;
    std::vector<std::uint32_t> stack_;  // modules being loaded, for cycle detection
    std::size_t bytes_ = 0;             // of every file read so far (max_program_bytes)
    // The root file's table names a policy (`policy: "…"`): it replaces every scenario's, as
    // --policy does. Unset: none does; set to none: it could not be read (already reported).
    std::optional<std::optional<std::uint32_t>> table_policy_;

    // A file given in memory is found by its name before the disk is asked.
    std::optional<std::string> read(const fs::path& path, std::string& why, bool regular_only) const {
        const std::string name = path.string();
        if (name.starts_with(builtin_stdlib_prefix))
            if (const BuiltinModule* m = builtin_module(name.substr(builtin_stdlib_prefix.size()))) return std::string(m->text);
        if (const std::string* text = in_memory(path)) return *text;
        return read_source(path, why, regular_only);
    }

    const std::string* in_memory(const fs::path& path) const {
        if (options_.files)
            for (const auto& [name, text] : *options_.files)
                if (fs::path(name).lexically_normal() == path.lexically_normal()) return &text;
        return nullptr;
    }

    fs::path identity(const fs::path& p) const {
        if (options_.files || p.string().starts_with(builtin_stdlib_prefix)) return p.lexically_normal();
        std::error_code ec;
        fs::path c = fs::weakly_canonical(p, ec);
        return ec ? p.lexically_normal() : c;
    }

    bool exists(const fs::path& path) const {
        std::error_code ec;
        return in_memory(path) || fs::exists(path, ec);
    }

    // A relative path names a file beside the importing one or, when there is none, the first
    // one along the import search path (a project's folders, then the shipped share/ethos).
    // When it is found nowhere, the file beside the importer is the one reported missing.
    fs::path locate(std::uint32_t from, const fs::path& relative) const {
        const fs::path beside = base_dir(from) / relative;
        if (relative.is_absolute() || exists(beside)) return beside;
        for (const fs::path& dir : options_.import_path)
            if (exists(dir / relative)) return dir / relative;
        return beside;
    }

    std::optional<std::uint32_t> find(const fs::path& id) const {
        for (std::uint32_t i = 0; i < program_.modules.size(); ++i)
            if (program_.modules[i].path == id) return i;
        return std::nullopt;
    }

    std::optional<std::uint32_t> load(const std::string& display, std::string text, bool stdlib) {
        bytes_ += text.size();
        const std::uint32_t file = sources_.add(display, std::move(text));
        auto parsed = parse_module(sources_, file, diags_, program_.nodes);   // ids unique across the program
        if (!parsed) return std::nullopt;
        const auto index = static_cast<std::uint32_t>(program_.modules.size());
        Module m;
        m.file = file;
        m.path = identity(display);
        m.stdlib = stdlib;
        m.ast = std::move(*parsed);
        program_.modules.push_back(std::move(m));
        stack_.push_back(index);
        // Decls live inside the module's vector, which no longer moves: pointers to them are stable.
        if (index == 0 && !options_.policy_override) link_table_policy(program_.modules[index].ast.decls);
        // Fetched after: loading the table's policy may have moved the module (not its decls).
        const std::vector<ast::Decl>& decls = program_.modules[index].ast.decls;
        for (const ast::Decl& d : decls) {
            if (d.kind == ast::DeclKind::import) link_import(index, d);
            if (d.kind == ast::DeclKind::scenario)
                for (const ast::ScenarioItem& item : d.items)
                    if (item.kind == ast::ScenarioItemKind::policy) link_policy(index, item);
        }
        stack_.pop_back();
        return index;
    }

    fs::path base_dir(std::uint32_t module) const {
        return fs::path(sources_.file(program_.modules[module].file).path()).parent_path();
    }

    std::optional<std::uint32_t> resolve(std::uint32_t from, const fs::path& target, Range where, bool stdlib,
                                         const char* what, bool searched) {
        const fs::path id = identity(target);
        if (id == program_.modules[from].path) {
            diags_.error("E0203", where, fmt::format("this {} names the file it is in", what));
            return std::nullopt;
        }
        if (auto existing = find(id)) {
            for (std::size_t i = 0; i < stack_.size(); ++i) {
                if (stack_[i] != *existing) continue;
                std::string chain;
                for (std::size_t j = i; j < stack_.size(); ++j)
                    chain += sources_.file(program_.modules[stack_[j]].file).path() + " → ";
                chain += sources_.file(program_.modules[*existing].file).path();
                diags_.error("E0202", where, fmt::format("import cycle: {}", chain),
                             "move the shared declarations into a module that both import");
                return std::nullopt;
            }
            return existing;
        }
        if (program_.modules.size() >= max_modules) {
            diags_.error("E0204", where, fmt::format("a program may have at most {} files", max_modules));
            return std::nullopt;
        }
        std::string why;
        auto text = read(target, why, true);
        if (!text) {
            auto& d = diags_.error("E0201", where, fmt::format("cannot read `{}`: {}", target.lexically_normal().string(), why));
            if (searched && !options_.import_path.empty() && why == "no such file") {
                std::vector<std::string> dirs;
                for (const fs::path& dir : options_.import_path) dirs.push_back(dir.string());
                d.help = fmt::format("it is not along the import path either: {}", fmt::join(dirs, ", "));
            }
            return std::nullopt;
        }
        if (bytes_ + text->size() > max_program_bytes) {
            diags_.error("E0205", where,
                         fmt::format("cannot read `{}`: with its {} bytes the program's files would hold {} bytes together; the limit is {} bytes (8 MiB)",
                                     target.lexically_normal().string(), text->size(), bytes_ + text->size(), max_program_bytes),
                         "a policy with its imports is normally a few kilobytes");
            return std::nullopt;
        }
        return load(target.lexically_normal().string(), std::move(*text), stdlib);
    }

    void link_import(std::uint32_t from, const ast::Decl& d) {
        fs::path target;
        bool stdlib = false;
        const Range where = d.import_std.empty() ? d.name.range
                                                 : Range{d.range.file, d.import_std.front().range.begin,
                                                         d.import_std.back().range.end};
        if (!d.import_std.empty()) {
            if (d.import_std.front().text != "std" || d.import_std.size() < 2) {
                diags_.error("E0206", where,
                             fmt::format("unknown module `{}`", d.import_std.front().text),
                             "standard modules are named `std.<name>`; other files are imported by a quoted path");
                return;
            }
            std::string shown, name;
            for (std::size_t i = 0; i < d.import_std.size(); ++i) {
                shown += (i == 0 ? "" : ".") + d.import_std[i].text;
                if (i > 0) name += (i == 1 ? "" : "/") + d.import_std[i].text;
            }
            name += ".policy";
            stdlib = true;
            std::vector<std::string> modules;   // every standard module, when this one is not among them
            if (options_.stdlib_dir) {
                target = *options_.stdlib_dir / name;
                std::error_code ec;
                if (!fs::is_regular_file(target, ec)) {
                    for (auto it = fs::recursive_directory_iterator(*options_.stdlib_dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
                        if (it->path().extension() == ".policy")
                            modules.push_back(std_module_name(it->path().lexically_relative(*options_.stdlib_dir)));
                    target.clear();
                }
            } else {
                target = std::string(builtin_stdlib_prefix) + name;
                if (!builtin_module(name)) {
                    for (const BuiltinModule& m : builtin_stdlib()) modules.push_back(std_module_name(m.name));
                    target.clear();
                }
            }
            const std::vector<std::string> available = siblings(modules, shown);
            if (target.empty()) {
                diags_.error("E0206", where, fmt::format("there is no standard module `{}`", shown),
                             available.empty() ? fmt::format("the standard library folder {} holds no module", options_.stdlib_dir->string())
                                               : fmt::format("the standard modules are {}", fmt::join(available, ", ")));
                return;
            }
        } else {
            target = locate(from, d.import_path);
        }
        if (auto m = resolve(from, target, where, stdlib, "import", !stdlib && !fs::path(d.import_path).is_absolute()))
            program_.modules[from].imports.push_back({*m, &d});
    }

    // The first table of the root file that names a policy; the checker reports any other that
    // names a different one.
    void link_table_policy(const std::vector<ast::Decl>& decls) {
        for (const ast::Decl& d : decls) {
            if (d.kind != ast::DeclKind::table) continue;
            for (const ast::Property& p : d.properties) {
                if (p.key.text != "policy" || p.value->kind != ast::ExprKind::string || p.value->parts.size() != 1 ||
                    p.value->parts.front().expr)
                    continue;   // not a plain string: the checker says so
                const std::string& text = p.value->parts.front().text;
                table_policy_ = resolve(0, locate(0, text), p.value->range, false, "policy", !fs::path(text).is_absolute());
                program_.table_policy = p.value->range;
                return;
            }
        }
    }

    void link_policy(std::uint32_t from, const ast::ScenarioItem& item) {
        std::optional<std::uint32_t> m;
        if (table_policy_) m = *table_policy_;
        else m = resolve(from, options_.policy_override ? *options_.policy_override : locate(from, item.text), item.name.range,
                         false, "policy", !options_.policy_override);
        if (m) program_.modules[from].policies[&item] = *m;
        else program_.modules[from].unread_policies.insert(&item);
    }
};

}  // namespace

Program load_program(SourceSet& sources, const std::string& root_path, const LoadOptions& options, Diagnostics& diags) {
    return Loader(sources, options, diags).run(root_path);
}

}  // namespace ethos::check
