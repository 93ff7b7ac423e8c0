#include "engine/graph/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <vector>
#include <fmt/format.h>

#include "engine/graph/graph.hpp"

namespace ethos::graph {

std::string python_repr(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    if (x == 0) return std::signbit(x) ? "-0.0" : "0.0";
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
    (void)ec;
    const std::string sci(buf, end);  // d.ddde±XX
    const auto epos = sci.find('e');
    std::string mant = sci.substr(0, epos);
    const int exp = std::stoi(sci.substr(epos + 1));
    const bool negative = mant[0] == '-';
    if (negative) mant.erase(0, 1);
    std::string digits;
    for (char c : mant)
        if (c != '.') digits += c;
    // Appended piece by piece: chains of `operator+` on temporaries make g++ 12 at -O3 report false -Wrestrict.
    std::string out;
    if (negative) out += '-';
    if (exp < -4 || exp >= 16) {
        out += digits[0];
        if (digits.size() > 1) {
            out += '.';
            out.append(digits, 1);
        }
        out += fmt::format("e{}{:02d}", exp < 0 ? '-' : '+', std::abs(exp));
    } else if (exp < 0) {
        out += "0.";
        out.append(static_cast<std::size_t>(-exp - 1), '0');
        out += digits;
    } else {
        const auto point = static_cast<std::size_t>(exp + 1);
        if (digits.size() <= point) {
            out += digits;
            out.append(point - digits.size(), '0');
            out += ".0";
        } else {
            out.append(digits, 0, point);
            out += '.';
            out.append(digits, point);
        }
    }
    return out;
}

namespace {

// Where the two ways of showing a value part: the language quotes only the strings directly
// inside a list (Python's repr of the list), a reader sees every string quoted.
struct Style {
    bool quote_every_string = false;
    TextCleaner clean = nullptr;
};

class Printer {
public:
    Printer(const Program& p, Style style) : p_(p), style_(style) {}

    // Lists and records are opened on a stack of their own, not by recursion: a value a run
    // builds step by step may nest as deep as the run is long.
    void value(const Value& root, bool in_list) {
        struct Open {
            const Value* v;
            std::size_t next;
            bool list;
        };
        std::vector<Open> open;
        const Value* v = &root;
        bool list = in_list;
        for (;;) {
            if (v && (v->kind == Kind::list || v->kind == Kind::record)) {
                out_ += v->kind == Kind::list ? "[" : "(";
                open.push_back({v, 0, v->kind == Kind::list});
            } else if (v) {
                scalar(*v, list);
            }
            if (open.empty()) return;
            Open& o = open.back();
            if (o.next == (o.v->items ? o.v->items->size() : 0)) {
                out_ += o.list ? "]" : ")";
                open.pop_back();
                v = nullptr;
                continue;
            }
            if (o.next) out_ += ", ";
            v = &(*o.v->items)[o.next++];
            list = o.list;
        }
    }

    std::string take() { return std::move(out_); }

private:
    const Program& p_;
    Style style_;
    std::string out_;

    void name(const std::string& text) { out_ += style_.clean ? style_.clean(text) : text; }

    void scalar(const Value& v, bool in_list) {
        switch (v.kind) {
            case Kind::none: out_ += "none"; return;
            case Kind::boolean: out_ += v.boolean ? "true" : "false"; return;
            case Kind::integer: out_ += std::to_string(v.integer); return;
            case Kind::number: out_ += python_repr(v.number); return;
            case Kind::string:
                if (style_.quote_every_string || in_list) {
                    out_ += '\'';
                    name(v.text);
                    out_ += '\'';
                } else {
                    name(v.text);
                }
                return;
            case Kind::enumeration:
                if (v.ref < p_.enums.size() && v.member < p_.enums[v.ref].labels.size()) name(p_.enums[v.ref].labels[v.member]);
                else out_ += fmt::format("enum {}.{}", v.ref, v.member);
                return;
            case Kind::behaviour:
                if (v.ref < p_.behaviours.size()) name(p_.behaviours[v.ref]);
                else out_ += fmt::format("#{}", v.ref);
                return;
            case Kind::list:
            case Kind::record: return;   // opened by value()
            case Kind::bin: out_ += fmt::format("bin {}", v.ref); return;
            case Kind::dist:
            case Kind::continuous: out_ += "distribution"; return;
            case Kind::threshold: out_ += fmt::format("threshold {}", v.ref); return;
        }
    }
};

std::string print(const Value& v, const Program& p, Style style) {
    Printer printer(p, style);
    printer.value(v, false);
    return printer.take();
}

}  // namespace

std::string language_text(const Value& v, const Program& program) { return print(v, program, {}); }

std::string python_list(const Value& list, const Program& program) { return language_text(list, program); }

std::string display_text(const Value& v, const Program& program, TextCleaner clean) {
    return print(v, program, {true, clean});
}

}  // namespace ethos::graph
