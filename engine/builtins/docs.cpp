// The reference of the built-ins in docs/language.md, written from the table so that the page
// lists exactly what the checker accepts (tests/builtins_test.cpp compares them byte for byte).
#include <string>
#include <string_view>

#include "engine/builtins/registry.hpp"

namespace ethos::builtins {

namespace {

// "abs(x: int) -> int | abs(x: number) -> number" → "`abs(x: int) -> int`, `abs(x: number) -> number`".
std::string overloads(std::string_view signature) {
    constexpr std::string_view separator = " | ";
    std::string out;
    while (true) {
        const std::size_t cut = signature.find(separator);
        out += '`';
        out += signature.substr(0, cut);
        out += '`';
        if (cut == std::string_view::npos) return out;
        out += ", ";
        signature.remove_prefix(cut + separator.size());
    }
}

}  // namespace

std::string reference_section() {
    std::string out(reference_begin);
    out += "Built-in functions (a `number` parameter also takes an `int`):\n\n";
    for (const Builtin& b : all()) {
        if (!b.callable) continue;
        out += "- ";
        out += overloads(b.signature);
        if (!b.module.empty()) {
            out += " (with `import ";
            out += b.module;
            out += ";`)";
        }
        out += ": ";
        out += b.doc;
        out += ".\n";
    }
    out += reference_end;
    return out;
}

}  // namespace ethos::builtins
