#include "render/svg.hpp"

#include <fmt/format.h>

#include "render/run_text.hpp"

namespace ethos::render::svg {

std::string escape(std::string_view s) {
    std::string out;
    for (char c : one_line(s)) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += c;
        }
    }
    return out;
}

I width_of(std::string_view s, I char_w) { return static_cast<I>(text_width(s)) * char_w; }

std::string document(I width, I height, std::string_view title, std::string_view body) {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "font-family=\"sans-serif\">\n",
        width, height);
    out += fmt::format("<title>{}</title>\n", escape(title));
    out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", width, height);
    out += body;
    out += "</svg>\n";
    return out;
}

}  // namespace ethos::render::svg
