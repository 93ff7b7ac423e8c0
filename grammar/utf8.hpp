// Strict UTF-8 (RFC 3629), written once for every text ethos reads: policy files and the fields
// of CSV case files. Refused: a NUL byte, a byte that cannot start or continue a character, an
// overlong encoding, a UTF-16 surrogate (U+D800–U+DFFF) and a code point above U+10FFFF.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ethos {

struct Utf8Problem {
    std::size_t at = 0;        // the byte offset of the character that is wrong
    std::string what;          // "invalid UTF-8 byte 0xFF", "a NUL byte", …
};

inline std::optional<Utf8Problem> check_utf8(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == 0) return Utf8Problem{i, "a NUL byte"};
        const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = len != 0 && i + len <= text.size();
        for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
        if (!ok) {
            char hex[8];
            static constexpr char digits[] = "0123456789ABCDEF";
            hex[0] = digits[c >> 4], hex[1] = digits[c & 0xF], hex[2] = 0;
            return Utf8Problem{i, std::string("invalid UTF-8 byte 0x") + hex};
        }
        const auto c1 = len > 1 ? static_cast<unsigned char>(text[i + 1]) : 0;
        if ((len == 2 && c < 0xC2) || (len == 3 && c == 0xE0 && c1 < 0xA0) || (len == 4 && c == 0xF0 && c1 < 0x90))
            return Utf8Problem{i, "an overlong UTF-8 encoding"};
        if (len == 3 && c == 0xED && c1 >= 0xA0) return Utf8Problem{i, "a UTF-16 surrogate (U+D800 to U+DFFF) encoded in UTF-8"};
        if (len == 4 && (c > 0xF4 || (c == 0xF4 && c1 >= 0x90))) return Utf8Problem{i, "a code point above U+10FFFF"};
        i += len;
    }
    return std::nullopt;
}

// Text that a client or a file gave, as a message shows it: whole up to `max_bytes`, else cut there
// (never inside a UTF-8 sequence) and ended with "…". A name or a value echoed in an error must not
// make the error as long as the input (a method name of 100 KB).
inline constexpr std::size_t max_shown_bytes = 120;
inline std::string cut_short(std::string_view text, std::size_t max_bytes = max_shown_bytes) {
    if (text.size() <= max_bytes) return std::string(text);
    std::size_t cut = max_bytes;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    std::string out(text.substr(0, cut));
    out += "…";
    return out;
}

}  // namespace ethos
