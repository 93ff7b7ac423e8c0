// Standard modules that opt a module in to something (std.compat.python): whether a module imports
// one itself, and the error when it does not. The opt-in is per module, not inherited through
// imports, so that a policy importing std.psrb (which opts in for its `reference` explanations)
// does not silently opt in too.
#include <fmt/format.h>

#include "engine/checker/checker_impl.hpp"

namespace ethos::check {

bool Checker::imports_std(std::uint32_t module, std::string_view dotted) const {
    for (const Import& imp : p_.program.modules[module].imports) {
        std::string name;
        for (const ast::Name& part : imp.decl->import_std) name += (name.empty() ? "" : ".") + part.text;
        if (name == dotted) return true;
    }
    return false;
}

bool Checker::require_import(std::uint32_t module, std::string_view std_module, const char* code, Range where,
                             std::string message) {
    if (imports_std(module, std_module)) return true;
    diags_.error(code, where, std::move(message),
                 fmt::format("add `import {};` at the top of this file to opt in", std_module));
    return false;
}

}  // namespace ethos::check
