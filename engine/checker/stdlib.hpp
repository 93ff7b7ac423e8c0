// The standard library, built into the engine: the sources of stdlib/**/*.policy, embedded when
// ethos is built (stdlib_embedded.cpp.in), so that nothing is looked up in a source tree at run
// time. A folder can replace them (LoadOptions::stdlib_dir).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ethos::check {

struct BuiltinModule {
    std::string_view name;   // "psrb.policy" for `std.psrb`, "compat/python.policy" for `std.compat.python`
    std::string_view text;
};

// How a built-in module's file is named in diagnostics and positions: `<stdlib>/psrb.policy`.
inline constexpr std::string_view builtin_stdlib_prefix = "<stdlib>/";

std::span<const BuiltinModule> builtin_stdlib();
const BuiltinModule* builtin_module(std::string_view name);   // null when there is none

// The import of the built-in module that declares `name` ("std.psrb"), if one does
// (stdlib_names.cpp): why a name of the standard library is unknown when its import is missing.
std::optional<std::string> std_module_declaring(std::string_view name);
// The help of an unknown name: the import that declares it, else the nearest of `known`.
std::string unknown_name_help(const std::string& name, const std::vector<std::string>& known);

}  // namespace ethos::check
