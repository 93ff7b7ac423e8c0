// Words that depend on a number, written once: "1 client", "2 clients".
#pragma once

#include <cstddef>
#include <fmt/format.h>
#include <string>
#include <string_view>

namespace ethos {

// `n` and the word, in the plural unless n is 1; `plural_word` for a word that does not take an s.
inline std::string plural(std::size_t n, std::string_view word, std::string_view plural_word = {}) {
    if (n == 1) return fmt::format("1 {}", word);
    if (!plural_word.empty()) return fmt::format("{} {}", n, plural_word);
    return fmt::format("{} {}s", n, word);
}

}  // namespace ethos
