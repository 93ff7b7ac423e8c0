// A width-aware document layout in the style of Wadler's "prettier printer" (as Prettier and
// gofmt's successors use it): the formatter describes a piece of text with the places where it
// may break, and the renderer breaks a group only when the group does not fit in the width left
// on its line. A group that holds a hard line break (a match's arms, a comment) always breaks.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ethos::layout {

class Doc {
public:
    enum class Kind {
        text,      // printed as it is; never holds a line break
        line,      // a space when its group is flat, else a line break and the indentation
        softline,  // nothing when flat, else a line break
        hardline,  // always a line break; the groups around it break
        if_break,  // its text only when its group is broken (a trailing comma)
        nest,      // its child, whose line breaks are indented one more step
        group,     // its child, flat if it fits, else broken
        fluid,     // ` child` flat if it fits; else the child flat on the next line, indented, if
                   // it fits there; else ` child` with the child's own groups broken
        choice,    // its first child flat if it fits; else the first of the others that fits
                   // up to its first line break; else the first, broken
        concat,
    };

    Doc() : kind_(Kind::concat) {}
    Doc(std::string text);                         // NOLINT: text is the common case
    Doc(const char* text) : Doc(std::string(text)) {}   // NOLINT

    static Doc line() { return Doc(Kind::line); }
    static Doc softline() { return Doc(Kind::softline); }
    static Doc hardline() { return Doc(Kind::hardline); }
    static Doc if_break(std::string text);
    static Doc nest(Doc child);
    static Doc group(Doc child);
    static Doc fluid(Doc child);
    // A group that always breaks, without breaking the groups around it (as a hard line would).
    static Doc broken_group(Doc child);
    static Doc choice(std::vector<Doc> alternatives);

    Doc& operator+=(Doc next);
    friend Doc operator+(Doc a, Doc b) { return std::move(a += std::move(b)); }

    Kind kind() const { return kind_; }
    const std::string& text() const { return text_; }
    const std::vector<Doc>& children() const { return children_; }
    // Its text width in columns (UTF-8 characters), for `text` and `if_break`.
    int width() const { return width_; }
    // True when a hard line break is inside, so the doc can never be printed flat.
    bool hard() const { return hard_; }
    // A group that breaks whether or not it fits (broken_group).
    bool always_broken() const { return always_broken_; }

private:
    explicit Doc(Kind kind);
    static Doc wrap(Kind kind, Doc child);   // a nest, group or fluid around `child`

    Kind kind_;
    std::string text_;
    int width_ = 0;
    bool hard_ = false;
    bool always_broken_ = false;
    std::vector<Doc> children_;
};

// `items` joined by `separator` (as in `a, b, c`, the line between them breaking).
Doc join(std::vector<Doc> items, const Doc& separator);

// Prints `doc` starting at `column`; a line break indents to `indent` plus the nests around it.
// Lines carry no trailing spaces.
std::string render(const Doc& doc, int width, int column, int indent, int indent_step);

}  // namespace ethos::layout
