#include "grammar/layout.hpp"

#include <utility>

namespace ethos::layout {
namespace {

int columns(const std::string& text) {
    int n = 0;
    for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;   // not a continuation byte
    return n;
}

enum class Mode { flat, broken };

struct Item {
    int indent;
    Mode mode;
    const Doc* doc;
};

// A nest or a concatenation, taken apart onto `stack` (its first part on top); false for the
// other kinds, which the printer and `fits` treat each their own way.
bool unfold(const Item& it, std::vector<Item>& stack, int step) {
    const auto& children = it.doc->children();
    if (it.doc->kind() == Doc::Kind::nest) {
        stack.push_back({it.indent + step, it.mode, &children.front()});
        return true;
    }
    if (it.doc->kind() != Doc::Kind::concat) return false;
    for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({it.indent, it.mode, &*c});
    return true;
}

// Whether `next`, printed flat, and what follows it up to the next line break fit in `width`
// columns. What follows is `rest`, the printer's stack (its top at the back), in its own modes.
bool fits(Item next, const std::vector<Item>& rest, int width, int step) {
    std::vector<Item> todo{next};
    std::size_t below = rest.size();
    while (width >= 0) {
        if (todo.empty()) {
            if (below == 0) return true;
            todo.push_back(rest[--below]);
        }
        const Item it = todo.back();
        todo.pop_back();
        if (unfold(it, todo, step)) continue;
        switch (it.doc->kind()) {
            case Doc::Kind::text:
                width -= it.doc->width();
                break;
            case Doc::Kind::line:
                if (it.mode == Mode::broken) return true;
                width -= 1;
                break;
            case Doc::Kind::softline:
                if (it.mode == Mode::broken) return true;
                break;
            case Doc::Kind::hardline:
                return true;
            case Doc::Kind::if_break:
                if (it.mode == Mode::broken) width -= it.doc->width();
                break;
            case Doc::Kind::group:
                todo.push_back({it.indent, it.doc->hard() || it.doc->always_broken() ? Mode::broken : it.mode,
                                &it.doc->children().front()});
                break;
            case Doc::Kind::choice:   // flat or broken, its first alternative is what it falls back to
                todo.push_back({it.indent, it.mode, &it.doc->children().front()});
                break;
            case Doc::Kind::nest:
            case Doc::Kind::concat:
                break;   // unfolded above
            case Doc::Kind::fluid:
                if (it.mode == Mode::broken) return true;
                width -= 1;
                todo.push_back({it.indent, it.mode, &it.doc->children().front()});
                break;
        }
    }
    return false;
}

}  // namespace

Doc::Doc(Kind kind) : kind_(kind), hard_(kind == Kind::hardline) {}

Doc::Doc(std::string text) : kind_(Kind::text), text_(std::move(text)), width_(columns(text_)) {}

Doc Doc::if_break(std::string text) {
    Doc d(Kind::if_break);
    d.width_ = columns(text);
    d.text_ = std::move(text);
    return d;
}

Doc Doc::wrap(Kind kind, Doc child) {
    Doc d(kind);
    d.hard_ = child.hard_;
    d.children_.push_back(std::move(child));
    return d;
}

Doc Doc::nest(Doc child) { return wrap(Kind::nest, std::move(child)); }
Doc Doc::group(Doc child) { return wrap(Kind::group, std::move(child)); }
Doc Doc::fluid(Doc child) { return wrap(Kind::fluid, std::move(child)); }

Doc Doc::broken_group(Doc child) {
    Doc d = group(std::move(child));
    d.always_broken_ = true;
    return d;
}

Doc Doc::choice(std::vector<Doc> alternatives) {
    Doc d(Kind::choice);
    d.hard_ = alternatives.front().hard_;
    d.children_ = std::move(alternatives);
    return d;
}

Doc& Doc::operator+=(Doc next) {
    if (kind_ != Kind::concat) {
        Doc first = std::move(*this);
        *this = Doc();
        children_.push_back(std::move(first));
        hard_ = children_.back().hard_;
    }
    hard_ = hard_ || next.hard_;
    if (next.kind_ == Kind::concat) {
        for (Doc& c : next.children_) children_.push_back(std::move(c));
    } else {
        children_.push_back(std::move(next));
    }
    return *this;
}

Doc join(std::vector<Doc> items, const Doc& separator) {
    Doc out;
    for (std::size_t i = 0; i < items.size(); ++i) {
        if (i) out += separator;
        out += std::move(items[i]);
    }
    return out;
}

std::string render(const Doc& doc, int width, int column, int indent, int indent_step) {
    std::string out;
    int col = column;
    int pending = 0;   // the indentation of a new line, written with its first text
    auto newline = [&](int to) {
        while (!out.empty() && out.back() == ' ') out.pop_back();
        out += '\n';
        col = to;
        pending = to;
    };
    auto write = [&](const Doc& d) {
        if (d.width() == 0 && d.text().empty()) return;
        out.append(static_cast<std::size_t>(pending), ' ');
        pending = 0;
        out += d.text();
        col += d.width();
    };
    std::vector<Item> stack{{indent, Mode::broken, &doc}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        if (unfold(it, stack, indent_step)) continue;
        switch (it.doc->kind()) {
            case Doc::Kind::text:
                write(*it.doc);
                break;
            case Doc::Kind::line:
                if (it.mode == Mode::flat) write(Doc(" "));
                else newline(it.indent);
                break;
            case Doc::Kind::softline:
                if (it.mode == Mode::broken) newline(it.indent);
                break;
            case Doc::Kind::hardline:
                newline(it.indent);
                break;
            case Doc::Kind::if_break:
                if (it.mode == Mode::broken) write(*it.doc);
                break;
            case Doc::Kind::group: {
                const Item flat{it.indent, Mode::flat, &it.doc->children().front()};
                const bool flat_fits = it.mode == Mode::flat || (!it.doc->hard() && !it.doc->always_broken() &&
                                                                 fits(flat, stack, width - col, indent_step));
                stack.push_back(flat_fits ? flat : Item{it.indent, Mode::broken, flat.doc});
                break;
            }
            case Doc::Kind::choice: {
                const auto& alternatives = it.doc->children();
                if (it.mode == Mode::flat) {
                    stack.push_back({it.indent, Mode::flat, &alternatives.front()});
                    break;
                }
                Item chosen{it.indent, Mode::broken, &alternatives.front()};
                const Item flat{it.indent, Mode::flat, &alternatives.front()};
                if (!alternatives.front().hard() && fits(flat, stack, width - col, indent_step)) {
                    chosen = flat;
                } else {
                    for (std::size_t i = 1; i < alternatives.size(); ++i) {
                        const Item candidate{it.indent, Mode::broken, &alternatives[i]};
                        if (fits(candidate, stack, width - col, indent_step)) {
                            chosen = candidate;
                            break;
                        }
                    }
                }
                stack.push_back(chosen);
                break;
            }
            case Doc::Kind::nest:
            case Doc::Kind::concat:
                break;   // unfolded above
            case Doc::Kind::fluid: {
                const Doc& child = it.doc->children().front();
                const int below = it.indent + indent_step;
                if (it.mode == Mode::flat ||
                    (!child.hard() && fits({it.indent, Mode::flat, &child}, stack, width - col - 1, indent_step))) {
                    write(Doc(" "));
                    stack.push_back({it.indent, Mode::flat, &child});
                } else if (!child.hard() && fits({below, Mode::flat, &child}, stack, width - below, indent_step)) {
                    newline(below);
                    stack.push_back({below, Mode::flat, &child});
                } else {
                    write(Doc(" "));
                    stack.push_back({it.indent, Mode::broken, &child});
                }
                break;
            }
        }
    }
    return out;
}

}  // namespace ethos::layout
