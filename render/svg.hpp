// What the SVG renderers (run timelines, sweep heat maps) share: escaping, text widths by an
// estimated advance per character, and the document around a drawing. Integers only, so that the
// same input gives the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ethos::render::svg {

using I = std::int64_t;

// Estimated advance of one character of sans-serif, by font size.
inline constexpr I char_w_16 = 10, char_w_12 = 7, char_w_11 = 6;

// Text and attribute values: valid UTF-8 without control characters, the five XML specials escaped.
std::string escape(std::string_view s);

// The estimated width of `s` in a font whose characters advance `char_w`.
I width_of(std::string_view s, I char_w);

// The XML declaration, the <svg> element of this size with `title`, a white background and `body`.
std::string document(I width, I height, std::string_view title, std::string_view body);

}  // namespace ethos::render::svg
