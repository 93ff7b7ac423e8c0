// Which standard module declares a name: the hint of a name that is unknown because its import is
// missing (`unknown function `t_positive``: `import std.psrb;`). Only asked when a program does
// not check, so the built-in modules are parsed then, not kept.
#include <fmt/format.h>

#include <string>

#include "engine/checker/stdlib.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/parser.hpp"
#include "grammar/suggest.hpp"

namespace ethos::check {

namespace {

// "psrb.policy" → "std.psrb"; "compat/python.policy" → "std.compat.python".
std::string import_name(std::string_view file) {
    std::string out = "std.";
    for (char c : file.substr(0, file.size() - std::string_view(".policy").size())) out += c == '/' ? '.' : c;
    return out;
}

}  // namespace

std::optional<std::string> std_module_declaring(std::string_view name) {
    for (const BuiltinModule& m : builtin_stdlib()) {
        SourceSet sources;
        Diagnostics ignored;
        const std::uint32_t file = sources.add(std::string(builtin_stdlib_prefix) + std::string(m.name), std::string(m.text));
        const std::optional<ast::Module> parsed = parse_module(sources, file, ignored);
        if (!parsed) continue;
        for (const ast::Decl& d : parsed->decls)
            if (d.kind != ast::DeclKind::import && d.name.text == name) return import_name(m.name);
    }
    return std::nullopt;
}

std::string unknown_name_help(const std::string& name, const std::vector<std::string>& known) {
    if (const std::optional<std::string> module = std_module_declaring(name))
        return fmt::format("`{}` is declared in the standard library: add `import {};`", name, *module);
    return did_you_mean(name, known);
}

}  // namespace ethos::check
