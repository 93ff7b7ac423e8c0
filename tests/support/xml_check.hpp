// A small XML well-formedness checker for the renderers' tests: one root element, balanced and
// properly nested tags, quoted attributes without duplicates, escaped text (no raw `<`, `&`
// outside an entity, nor `>`: stricter than XML, to catch a missing escape), known entities,
// comments, an XML declaration. No DTDs, no CDATA. Returns "" when well-formed, else the first
// problem and its byte offset.
#pragma once

#include <cctype>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace ethos::test {

inline std::string xml_check(std::string_view s) {
    std::size_t i = 0;
    std::vector<std::string> open;
    bool root_seen = false;
    const auto fail = [&](const std::string& what) { return what + " at offset " + std::to_string(i); };
    const auto name_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; };
    const auto name_char = [&](char c) {
        return name_start(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
    };
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    const auto skip_space = [&] {
        while (i < s.size() && space(s[i])) ++i;
    };
    const auto read_name = [&]() -> std::string {
        const std::size_t b = i;
        if (i >= s.size() || !name_start(s[i])) return {};
        while (i < s.size() && name_char(s[i])) ++i;
        return std::string(s.substr(b, i - b));
    };
    // An entity reference at s[i] == '&': advances past it, or returns false.
    const auto entity = [&]() {
        const std::size_t semi = s.find(';', i);
        if (semi == std::string_view::npos || semi - i > 10) return false;
        const std::string_view e = s.substr(i + 1, semi - i - 1);
        bool ok = e == "amp" || e == "lt" || e == "gt" || e == "quot" || e == "apos";
        if (!ok && e.size() > 1 && e[0] == '#') {
            const bool hex = e[1] == 'x';
            const std::string_view digits = e.substr(hex ? 2 : 1);
            ok = !digits.empty();
            for (char c : digits) ok = ok && (hex ? std::isxdigit(static_cast<unsigned char>(c)) : std::isdigit(static_cast<unsigned char>(c)));
        }
        if (ok) i = semi + 1;
        return ok;
    };
    const auto control = [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u < 0x20 && c != '\t' && c != '\n' && c != '\r';
    };

    if (s.substr(0, 5) == "<?xml") {
        const std::size_t end = s.find("?>");
        if (end == std::string_view::npos) return fail("unterminated XML declaration");
        i = end + 2;
    }
    while (i < s.size()) {
        if (s[i] != '<') {
            if (open.empty()) {
                if (!space(s[i])) return fail("text outside the root element");
                ++i;
                continue;
            }
            if (s[i] == '&') {
                if (!entity()) return fail("unescaped '&' or unknown entity");
                continue;
            }
            if (s[i] == '>') return fail("unescaped '>' in text");
            if (control(s[i])) return fail("control character in text");
            ++i;
            continue;
        }
        if (s.substr(i, 4) == "<!--") {
            const std::size_t end = s.find("-->", i + 4);
            if (end == std::string_view::npos) return fail("unterminated comment");
            if (s.substr(i + 4, end - i - 4).find("--") != std::string_view::npos) return fail("'--' inside a comment");
            i = end + 3;
            continue;
        }
        if (s.substr(i, 2) == "<!" || s.substr(i, 2) == "<?") return fail("declaration, CDATA or processing instruction");
        if (s.substr(i, 2) == "</") {
            i += 2;
            const std::string name = read_name();
            if (name.empty()) return fail("bad closing tag name");
            skip_space();
            if (i >= s.size() || s[i] != '>') return fail("closing tag </" + name + " not ended by '>'");
            ++i;
            if (open.empty() || open.back() != name)
                return fail("</" + name + "> closes " + (open.empty() ? std::string("nothing") : "<" + open.back() + ">"));
            open.pop_back();
            continue;
        }
        ++i;
        const std::string name = read_name();
        if (name.empty()) return fail("bad tag name (raw '<' in text?)");
        if (open.empty()) {
            if (root_seen) return fail("a second root element <" + name + ">");
            root_seen = true;
        }
        std::set<std::string> attributes;
        bool self_closing = false;
        for (;;) {
            const std::size_t before = i;
            skip_space();
            if (i >= s.size()) return fail("unterminated tag <" + name + ">");
            if (s[i] == '>') {
                ++i;
                break;
            }
            if (s.substr(i, 2) == "/>") {
                i += 2;
                self_closing = true;
                break;
            }
            if (i == before) return fail("no space before an attribute of <" + name + ">");
            const std::string attr = read_name();
            if (attr.empty()) return fail("bad attribute name in <" + name + ">");
            if (!attributes.insert(attr).second) return fail("duplicate attribute " + attr);
            skip_space();
            if (i >= s.size() || s[i] != '=') return fail("attribute " + attr + " without '='");
            ++i;
            skip_space();
            if (i >= s.size() || (s[i] != '"' && s[i] != '\'')) return fail("attribute " + attr + " not quoted");
            const char quote = s[i++];
            while (i < s.size() && s[i] != quote) {
                if (s[i] == '<') return fail("'<' in attribute " + attr);
                if (s[i] == '&') {
                    if (!entity()) return fail("unescaped '&' in attribute " + attr);
                    continue;
                }
                if (control(s[i])) return fail("control character in attribute " + attr);
                ++i;
            }
            if (i >= s.size()) return fail("unterminated attribute " + attr);
            ++i;
        }
        if (!self_closing) open.push_back(name);
    }
    if (!open.empty()) return fail("<" + open.back() + "> is never closed");
    if (!root_seen) return fail("no root element");
    return {};
}

}  // namespace ethos::test
