#include "checked_program.hpp"

namespace ethos::test {

std::optional<check::CheckedProgram> load_checked(SourceSet& sources, const std::filesystem::path& file,
                                                  const check::LoadOptions& options, std::string& problems) {
    Diagnostics diags;
    auto program = check::load_program(sources, file.string(), options, diags);
    auto checked = check::check_program(std::move(program), sources, {.warn_unused = false}, diags);
    for (const auto& d : diags.sorted(sources)) problems += render_text(d, sources);
    if (diags.has_errors()) return std::nullopt;
    return checked;
}

}  // namespace ethos::test
