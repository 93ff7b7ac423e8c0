#include "grammar/formatter.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <optional>

#include "grammar/layout.hpp"

namespace ethos {
namespace {

using namespace ast;

constexpr int indent_width = 2;   // as the shipped files and the docs were always written

// Binding strength, loosest first; an operand looser than its slot is parenthesised.
enum Prec : int { p_prefix = 0, p_coalesce, p_or, p_and, p_not, p_compare, p_sum, p_product, p_unary, p_postfix };

int binary_prec(const std::string& op) {
    if (op == "??") return p_coalesce;
    if (op == "or") return p_or;
    if (op == "and") return p_and;
    if (op == "+" || op == "-") return p_sum;
    if (op == "*" || op == "/" || op == "%") return p_product;
    return p_compare;
}

int prec(const Expr& e) {
    switch (e.kind) {
        case ExprKind::conditional:
        case ExprKind::let:
        case ExprKind::iterate:
            return p_prefix;
        case ExprKind::binary:
            return binary_prec(e.op);
        case ExprKind::unary:
            return e.op == "not" ? p_not : p_unary;
        case ExprKind::call:
        case ExprKind::reduce:
        case ExprKind::field:
        case ExprKind::index:
            return p_postfix;
        default:
            return p_postfix + 1;
    }
}

std::string escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            case '{':
                out += "\\{";
                break;
            case '}':
                out += "\\}";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// A catalogue pattern has no interpolation, so its braces stay as they are.
std::string escape_pattern(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '{' || c == '}') out += c;
        else out += escape(std::string(1, c));
    }
    return out;
}

std::string pad(int level) { return std::string(static_cast<std::size_t>(level * indent_width), ' '); }

using layout::Doc;

constexpr int unlimited = 1 << 28;
// A call hugs its last argument only when the arguments before it take at most this many columns:
// past that, the hugged argument's items would start far from the line's beginning.
constexpr std::size_t max_hugging_columns = 40;

// Where the layout printer keeps comments; expressions ask it only around match arms, the one
// expression that always spans lines.
struct CommentHook {
    virtual ~CommentHook() = default;
    // The comments that start before `offset`, in order; "" stands for a blank line between them.
    virtual std::vector<std::string> before(std::uint32_t offset) = 0;
    // ` // …` when a comment follows `end` on the same source line, else "".
    virtual std::string trailing(std::uint32_t end) = 0;
};

// `-x` printed before an operand that itself starts with a minus needs a space (`- -x`).
bool starts_with_minus(const Expr& e) {
    if (e.kind == ExprKind::unary) return e.op != "not";
    return (e.kind == ExprKind::integer || e.kind == ExprKind::number) && e.spelling.starts_with("-");
}

// `items` in brackets: `f(a, b)` flat, or one item per line with a trailing comma.
// `broken`: one item a line whether or not they fit (the last argument a call hugs).
Doc bracketed(const std::string& open, std::vector<Doc> items, const std::string& close, bool broken = false) {
    if (items.empty()) return Doc(open + close);
    Doc inside = open + Doc::nest(Doc::softline() + layout::join(std::move(items), "," + Doc::line())) +
                 Doc::if_break(",") + Doc::softline() + close;
    return broken ? Doc::broken_group(std::move(inside)) : Doc::group(std::move(inside));
}

// The expressions that read better broken after their `=` than inside: a chain of conditions,
// a `let`, a chain of operators (a comparison, which does not break, is not one).
bool breaks_after_operator(const Expr& e) {
    return e.kind == ExprKind::conditional || e.kind == ExprKind::let || e.kind == ExprKind::iterate ||
           (e.kind == ExprKind::binary && binary_prec(e.op) != p_compare);
}

struct ExprPrinter {
    CommentHook* hook = nullptr;

    Doc operand(const Expr& e, int min_prec) {
        Doc d = expr(e);
        return prec(e) < min_prec ? "(" + d + ")" : d;
    }

    std::string flat(const Expr& e) { return layout::render(expr(e), unlimited, 0, 0, indent_width); }

    std::string string_text(const std::vector<StringPart>& parts) {
        std::string out = "\"";
        for (const StringPart& p : parts) out += p.expr ? "{" + flat(*p.expr) + "}" : escape(p.text);
        return out + "\"";
    }

    // A call or a list as its opening (`f(`, `[`), items and closing, so that it can be laid out
    // both ways; none for anything else.
    struct Bracketed {
        Doc head;
        std::string open, close;
        std::vector<Doc> items;
    };
    std::optional<Bracketed> bracketed_parts(const Expr& e) {
        if (e.kind == ExprKind::list && !e.operands.empty()) {
            Bracketed b{Doc(), "[", "]", {}};
            for (const ExprPtr& x : e.operands) b.items.push_back(expr(*x));
            return b;
        }
        if (e.kind == ExprKind::call && !e.args.empty() && !sole_string(e))
            return Bracketed{operand(*e.operands[0], p_postfix), "(", ")", arg_docs(e.args)};
        return std::nullopt;
    }

    // A sole string argument stays with its call: breaking would not shorten the line.
    static bool sole_string(const Expr& call) {
        return call.args.size() == 1 && !call.args[0].label && call.args[0].value->kind == ExprKind::string;
    }

    // `f(a, b)`, else, when the last argument is a call or a list and the others are short,
    // `f(a, g(` with g's arguments one a line (Prettier's hug of the last argument), else one
    // argument a line.
    Doc call(const Expr& e) {
        Doc callee = operand(*e.operands[0], p_postfix);
        if (sole_string(e)) return callee + "(" + expr(*e.args[0].value) + ")";
        if (e.args.empty()) return callee + "()";
        std::vector<Doc> args;
        for (std::size_t i = 0; i + 1 < e.args.size(); ++i)
            args.push_back((e.args[i].label ? Doc(e.args[i].label->text + ": ") : Doc()) + expr(*e.args[i].value));
        const Arg& last = e.args.back();
        const Doc label = last.label ? Doc(last.label->text + ": ") : Doc();
        std::size_t before = 0;   // the columns of the arguments before the last, flat
        for (const Doc& a : args) before += layout::render(a, unlimited, 0, 0, indent_width).size() + 2;
        std::optional<Bracketed> inner = before <= max_hugging_columns ? bracketed_parts(*last.value) : std::nullopt;
        if (!inner) {
            args.push_back(label + expr(*last.value));
            return callee + bracketed("(", std::move(args), ")");
        }
        Doc hugged = callee + "(";
        for (const Doc& a : args) hugged += a + ", ";
        hugged += label + inner->head + bracketed(inner->open, inner->items, inner->close, true) + ")";
        args.push_back(label + inner->head + bracketed(inner->open, std::move(inner->items), inner->close));
        Doc broken = callee + bracketed("(", std::move(args), ")");
        return Doc::choice({std::move(broken), std::move(hugged)});
    }

    std::vector<Doc> arg_docs(const std::vector<Arg>& args) {
        std::vector<Doc> out;
        for (const Arg& a : args) out.push_back((a.label ? Doc(a.label->text + ": ") : Doc()) + expr(*a.value));
        return out;
    }

    std::string pattern_text(const Pattern& p) {
        switch (p.kind) {
            case PatternKind::wildcard:
                return "_";
            case PatternKind::none:
                return "none";
            case PatternKind::literal:
                return flat(*p.literal);
            case PatternKind::path: {
                std::string out;
                for (std::size_t i = 0; i < p.path.size(); ++i) out += (i ? "." : "") + p.path[i].text;
                return out;
            }
        }
        return {};
    }

    // `value` after `head` (which ends in `=` or `:`): on the same line if it fits, else on the
    // next one, indented; a value that does not fit there either (a call, a list) stays on the
    // line and breaks inside, but a chain always goes to the next line.
    Doc assignment(Doc head, const Expr& value) {
        if (!breaks_after_operator(value)) return head + Doc::fluid(expr(value));
        return Doc::group(head + Doc::nest(Doc::line() + expr(value)));
    }

    // `a op b op c` of one precedence, broken before each operator. A comparison does not
    // break: its operands are short, or a string that breaking would not shorten.
    Doc binary_chain(const Expr& e) {
        const int p = binary_prec(e.op);
        if (p == p_compare)
            return operand(*e.operands[0], p + 1) + " " + e.op + " " + operand(*e.operands[1], p + 1);
        std::vector<const Expr*> chain{&e};
        while (chain.back()->operands[0]->kind == ExprKind::binary && binary_prec(chain.back()->operands[0]->op) == p)
            chain.push_back(chain.back()->operands[0].get());
        Doc rest;
        for (auto it = chain.rbegin(); it != chain.rend(); ++it)
            rest += Doc::line() + (*it)->op + " " + operand(*(*it)->operands[1], p + 1);
        return Doc::group(operand(*chain.back()->operands[0], p) + Doc::nest(std::move(rest)));
    }

    // `if … then … else if … then … else …`, one branch per line when broken. A condition or a
    // branch that is itself an `if` or a `let` is parenthesised, which the reader needs.
    Doc conditional_chain(const Expr& e) {
        Doc out;
        const Expr* at = &e;
        bool first = true;
        while (at->kind == ExprKind::conditional) {
            const Doc branch = (first ? "if " : "else if ") + operand(*at->operands[0], p_coalesce) + " then" +
                               after_keyword(operand(*at->operands[1], p_coalesce));
            out += (first ? Doc() : Doc::line()) + Doc::group(branch);
            first = false;
            at = at->operands[2].get();
        }
        out += Doc::line() + Doc::group("else" + after_keyword(expr(*at)));
        return Doc::group(std::move(out));
    }

    // A branch after `then` or `else`: on the keyword's line if it fits, else on the next; a
    // match stays on the keyword's line, its arms below.
    static Doc after_keyword(Doc branch) {
        if (branch.hard()) return " " + branch;
        return Doc::nest(Doc::line() + std::move(branch));
    }

    Doc match(const Expr& e) {
        Doc arms;
        auto comments = [&](std::uint32_t offset) {
            if (!hook) return;
            for (const std::string& c : hook->before(offset)) arms += Doc::hardline() + c;
        };
        for (const Arm& arm : e.arms) {
            comments(arm.range.begin);
            std::string patterns;
            for (std::size_t i = 0; i < arm.patterns.size(); ++i)
                patterns += (i ? " | " : "") + pattern_text(arm.patterns[i]);
            arms += Doc::hardline() + assignment(patterns + " =>", *arm.value) + ",";
            if (hook) arms += hook->trailing(arm.range.end);
        }
        comments(e.range.end);
        return "match " + expr(*e.operands[0]) + " {" + Doc::nest(std::move(arms)) + Doc::hardline() + "}";
    }

    Doc expr(const Expr& e) {
        switch (e.kind) {
            case ExprKind::integer:
            case ExprKind::number:
                return e.spelling;
            case ExprKind::string:
                return string_text(e.parts);
            case ExprKind::boolean:
                return e.bool_value ? "true" : "false";
            case ExprKind::none:
                return "none";
            case ExprKind::name:
                return e.name.text;
            case ExprKind::unary:
                if (e.op == "not") return "not " + operand(*e.operands[0], p_not);
                return (starts_with_minus(*e.operands[0]) && prec(*e.operands[0]) >= p_unary ? "- " : "-") +
                       operand(*e.operands[0], p_unary);
            case ExprKind::binary:
                return binary_chain(e);
            case ExprKind::conditional:
                return conditional_chain(e);
            case ExprKind::let:
                return Doc::group("let " + e.name.text + " = " + expr(*e.operands[0]) + " in" + Doc::line() +
                                  expr(*e.operands[1]));
            case ExprKind::iterate:
                return Doc::group("iterate " + e.name.text + " = " + expr(*e.operands[0]) + " up to " + expr(*e.operands[1]) +
                                  " {" + Doc::nest(Doc::line() + expr(*e.operands[2])) + Doc::line() + "}");
            case ExprKind::match:
                return match(e);
            case ExprKind::call:
                return call(e);
            case ExprKind::reduce: {
                Doc inside = e.name.text + " in " + expr(*e.operands[1]);
                if (e.where) inside += Doc::line() + "where " + expr(*e.where);
                inside += ":" + Doc::line() + expr(*e.operands[2]);
                return operand(*e.operands[0], p_postfix) +
                       Doc::group("(" + Doc::nest(Doc::softline() + inside) + Doc::softline() + ")");
            }
            case ExprKind::field:
                return operand(*e.operands[0], p_postfix) + "." + e.name.text;
            case ExprKind::index:
                return operand(*e.operands[0], p_postfix) + "[" + expr(*e.operands[1]) + "]";
            case ExprKind::list: {
                std::vector<Doc> items;
                for (const ExprPtr& x : e.operands) items.push_back(expr(*x));
                return bracketed("[", std::move(items), "]");
            }
        }
        return {};
    }

    std::string type_text(const Type& t) {
        std::string out;
        switch (t.kind) {
            case TypeKind::number:
                out = "number";
                break;
            case TypeKind::integer:
                out = "int";
                break;
            case TypeKind::boolean:
                out = "bool";
                break;
            case TypeKind::string:
                out = "string";
                break;
            case TypeKind::dist:
                out = "dist";
                break;
            case TypeKind::bin:
                out = "bin";
                break;
            case TypeKind::behaviour:
                out = "behaviour";
                break;
            case TypeKind::list:
                out = "list<" + type_text(*t.element) + ">";
                break;
            case TypeKind::named:
                out = t.name.text;
                break;
        }
        if (t.lo) out += " in [" + flat(*t.lo) + ", " + flat(*t.hi) + "]";
        if (t.optional) out += "?";
        return out;
    }
};

// ---------------------------------------------------------------- the layout printer

class Printer : CommentHook {
public:
    Printer(const Module& m, const SourceSet& sources, int width)
        : m_(m), text_(sources.file(m.file).text()), width_(width) {}

    std::string run() {
        std::uint32_t prev_end = 0;
        bool first = true;
        for (const Decl& d : m_.decls) {
            item_start(d.range, prev_end, first, 0);
            decl(d);
            item_end(d.range);
            prev_end = d.range.end;
            first = false;
        }
        flush_comments(static_cast<std::uint32_t>(text_.size()) + 1, 0, prev_end, first);
        align_trailing_comments();
        return out_;
    }

private:
    const Module& m_;
    std::string_view text_;
    int width_;
    std::string out_;
    std::vector<std::size_t> trailing_;   // where in `out_` the comments after items start
    std::size_t next_comment_ = 0;

    // True when the source has an empty line between the two offsets.
    bool blank_between(std::uint32_t from, std::uint32_t to) const {
        int newlines = 0;
        for (std::uint32_t i = from; i < to && i < text_.size(); ++i) {
            const char c = text_[i];
            if (c == '\n') {
                if (++newlines >= 2) return true;
            } else if (c != ' ' && c != '\t' && c != '\r') {
                newlines = 0;
            }
        }
        return false;
    }

    std::string_view comment_text(const Comment& c) const {
        std::string_view s = text_.substr(c.range.begin, c.range.end - c.range.begin);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        return s;
    }

    // Takes every pending comment that starts before `offset`; "" stands for a blank line.
    std::vector<std::string> take_comments(std::uint32_t offset, std::uint32_t prev_end, bool first) {
        std::vector<std::string> lines;
        while (next_comment_ < m_.comments.size() && m_.comments[next_comment_].range.begin < offset) {
            const Comment& c = m_.comments[next_comment_++];
            if (!first && blank_between(prev_end, c.range.begin)) lines.emplace_back();
            lines.emplace_back(comment_text(c));
            prev_end = c.range.end;
            first = false;
        }
        last_end_ = prev_end;
        last_first_ = first;
        return lines;
    }

    // Prints every pending comment that starts before `offset`, each on its own line.
    void flush_comments(std::uint32_t offset, int level, std::uint32_t prev_end, bool first) {
        for (const std::string& line : take_comments(offset, prev_end, first))
            out_ += (line.empty() ? "" : pad(level) + line) + "\n";
    }

    std::uint32_t last_end_ = 0;
    bool last_first_ = true;

    void item_start(Range r, std::uint32_t prev_end, bool first, int level) {
        flush_comments(r.begin, level, prev_end, first);
        if (!last_first_ && blank_between(last_end_, r.begin)) out_ += "\n";
        out_ += pad(level);
    }

    // Ends the current line, keeping a comment that followed the item on the same source line.
    void item_end(Range r) {
        if (next_comment_ < m_.comments.size()) {
            const Comment& c = m_.comments[next_comment_];
            if (c.range.begin >= r.end &&
                text_.substr(r.end, c.range.begin - r.end).find('\n') == std::string_view::npos) {
                trailing_.push_back(out_.size());
                out_ += " " + std::string(comment_text(c));
                ++next_comment_;
            }
        }
        out_ += "\n";
    }

    // Lines in a row whose items end in a comment get their comments in one column, as gofmt
    // does (a comment that a multi-line item ends with starts a run of its own).
    void align_trailing_comments() {
        std::string aligned;
        std::size_t copied = 0;
        for (std::size_t i = 0; i < trailing_.size();) {
            auto line_start = [&](std::size_t at) {
                const std::size_t nl = out_.rfind('\n', at);
                return nl == std::string::npos ? 0 : nl + 1;
            };
            auto code_width = [&](std::size_t at) {
                int n = 0;
                for (std::size_t k = line_start(at); k < at; ++k) n += (static_cast<unsigned char>(out_[k]) & 0xC0) != 0x80;
                return n;
            };
            std::size_t j = i + 1;
            while (j < trailing_.size() && line_start(trailing_[j]) == out_.find('\n', trailing_[j - 1]) + 1) ++j;
            int column = 0;
            for (std::size_t k = i; k < j; ++k) column = std::max(column, code_width(trailing_[k]));
            for (std::size_t k = i; k < j; ++k) {
                aligned.append(out_, copied, trailing_[k] - copied);
                aligned.append(static_cast<std::size_t>(column - code_width(trailing_[k])), ' ');
                copied = trailing_[k];
            }
            i = j;
        }
        aligned.append(out_, copied);
        out_ = std::move(aligned);
    }

    // `{`, the items printed by `body`, pending comments, `}`.
    template <typename Body>
    void braces(Range whole, int level, Body body, bool opened = false) {
        out_ += opened ? "\n" : "{\n";
        body();
        flush_comments(whole.end, level + 1, last_end_, last_first_);
        out_ += pad(level) + "}";
    }

    // A list of items in a body; each knows its range and prints itself after the indentation.
    template <typename Items, typename Print>
    void items(const Items& list, std::uint32_t body_begin, int level, Print print, bool first = true) {
        std::uint32_t prev = body_begin;
        for (const auto& item : list) {
            item_start(item_range(item), prev, first, level);
            print(item);
            item_end(item_range(item));
            prev = item_range(item).end;
            first = false;
        }
        last_end_ = prev;
        last_first_ = first;
    }

    static Range item_range(const Property& p) { return p.range; }
    static Range item_range(const Field& f) { return f.range; }
    static Range item_range(const EnumMember& m) { return m.range; }
    static Range item_range(const ScenarioItem& s) { return s.range; }
    static Range item_range(const StmtPtr& s) { return s->range; }
    static Range item_range(const Var& v) { return v.range; }
    static Range item_range(const Handler& h) { return h.range; }
    static Range item_range(const Agent& a) { return a.range; }
    static Range item_range(const Feature& f) { return f.range; }
    static Range item_range(const Param& p) { return p.range; }
    static Range item_range(const CatalogueItem& c) { return c.range; }

    Doc ex(const Expr& e) { return ExprPrinter{this}.expr(e); }
    Doc assignment(Doc head, const Expr& value) { return ExprPrinter{this}.assignment(std::move(head), value); }
    std::string type_text(const Type& t) { return ExprPrinter{}.type_text(t); }

    int column() const {
        const std::size_t line = out_.rfind('\n');
        int n = 0;
        for (std::size_t i = line == std::string::npos ? 0 : line + 1; i < out_.size(); ++i)
            n += (static_cast<unsigned char>(out_[i]) & 0xC0) != 0x80;
        return n;
    }

    // Prints `doc` from the current column; `then` is printed after it (a block's `{`), and
    // counts in the width of its last line.
    void emit(const Doc& doc, int level, const std::string& then = "") {
        out_ += layout::render(doc + then, width_, column(), level * indent_width, indent_width);
    }

    std::vector<std::string> before(std::uint32_t offset) override {
        return take_comments(offset, last_end_, last_first_);
    }

    std::string trailing(std::uint32_t end) override {
        if (next_comment_ < m_.comments.size()) {
            const Comment& c = m_.comments[next_comment_];
            if (c.range.begin >= end && text_.substr(end, c.range.begin - end).find('\n') == std::string_view::npos) {
                ++next_comment_;
                last_end_ = c.range.end;
                return " " + std::string(comment_text(c));
            }
        }
        return {};
    }

    // `head { a, b }` when it fits, else one item a line, each with its comma.
    static Doc one_line_or_each(const std::string& head, std::vector<Doc> items) {
        if (items.empty()) return head + " {}";
        return Doc::group(head + " {" + Doc::nest(Doc::line() + layout::join(std::move(items), "," + Doc::line())) +
                          Doc::if_break(",") + Doc::line() + "}");
    }

    void property(const Property& p, int level) { emit(assignment(p.key.text + ":", *p.value) + ";", level); }

    // `opened`: the `{` is printed already, with what precedes it.
    void block(const std::vector<StmtPtr>& body, Range whole, int level, bool opened = false) {
        if (body.empty() && !has_comment_inside(whole)) {
            out_ += opened ? "}" : "{}";
            return;
        }
        braces(
            whole, level, [&] { items(body, whole.begin, level + 1, [&](const StmtPtr& s) { stmt(*s, level + 1); }); },
            opened);
    }

    bool has_comment_inside(Range r) const {
        return next_comment_ < m_.comments.size() && m_.comments[next_comment_].range.begin < r.end;
    }

    void stmt(const Stmt& s, int level) {
        switch (s.kind) {
            case StmtKind::let:
                emit(assignment("let " + s.name.text + (s.type ? ": " + type_text(*s.type) : "") + " =",
                                *s.value) +
                         ";",
                     level);
                break;
            case StmtKind::assign: {
                std::string place;
                for (std::size_t i = 0; i < s.place.size(); ++i)
                    place += i < s.place_index.size() && s.place_index[i] ? "[" + ExprPrinter{this}.flat(*s.place_index[i]) + "]"
                                                                          : (i ? "." : "") + s.place[i].text;
                emit(assignment(place + " " + s.op, *s.value) + ";", level);
                break;
            }
            case StmtKind::if_:
                for (std::size_t i = 0; i < s.branches.size(); ++i) {
                    const Branch& b = s.branches[i];
                    if (i) out_ += " else ";
                    if (b.condition) {
                        emit("if " + ex(*b.condition), level, " {");
                        block(b.body, b.range, level, true);
                    } else {
                        block(b.body, b.range, level);
                    }
                }
                break;
            case StmtKind::for_:
                emit("for " + s.name.text + " in " + ex(*s.value), level, " {");
                block(s.body, s.range, level, true);
                break;
            case StmtKind::propose:
                emit("propose " + ex(*s.value) + ";", level);
                break;
            case StmtKind::expr:
                emit(ex(*s.value) + ";", level);
                break;
            case StmtKind::end:
                emit("end " + ex(*s.value) + ";", level);
                break;
        }
    }

    void agent(const Agent& a, int level) {
        out_ += (a.sink ? "sink " : "agent ") + a.name.text + " \"" + escape(a.id) + "\"";
        if (a.receives) out_ += " receives " + type_text(*a.receives);
        if (a.sink) {
            out_ += ";";
            return;
        }
        out_ += " ";
        braces(a.range, level, [&] {
            // Canonical order: variables first, then handlers.
            items(a.vars, a.range.begin, level + 1, [&](const Var& v) {
                emit(assignment("var " + v.name.text + ": " + type_text(*v.type) + " =", *v.init) + ";",
                     level + 1);
            });
            const std::uint32_t after_vars = a.vars.empty() ? a.range.begin : a.vars.back().range.end;
            items(
                a.handlers, after_vars, level + 1,
                [&](const Handler& h) {
                    out_ += "on " + h.event.text + " ";
                    block(h.body, h.range, level + 1);
                },
                a.vars.empty());
        });
    }

    void simple_list_body(const Decl& d, int level) {
        items(d.properties, d.range.begin, level + 1, [&](const Property& p) { property(p, level + 1); });
    }

    void decl(const Decl& d) {
        const int level = 0;
        switch (d.kind) {
            case DeclKind::import:
                out_ += "import ";
                if (!d.import_std.empty()) {
                    for (std::size_t i = 0; i < d.import_std.size(); ++i) out_ += (i ? "." : "") + d.import_std[i].text;
                } else {
                    out_ += "\"" + escape(d.import_path) + "\"";
                }
                if (d.alias) out_ += " as " + d.alias->text;
                out_ += ";";
                break;
            case DeclKind::enum_: {
                auto member = [&](const EnumMember& m) {
                    std::string out = m.name.text;
                    if (m.code) out += fmt::format(" = {}", *m.code);
                    if (m.label) out += " \"" + escape(*m.label) + "\"";
                    return out;
                };
                if (!has_comment_inside(d.range)) {
                    std::vector<Doc> members;
                    for (const EnumMember& m : d.members) members.emplace_back(member(m));
                    emit(one_line_or_each("enum " + d.name.text, std::move(members)), level);
                    break;
                }
                out_ += "enum " + d.name.text + " ";
                braces(d.range, level, [&] {
                    items(d.members, d.range.begin, level + 1, [&](const EnumMember& m) { out_ += member(m) + ","; });
                });
                break;
            }
            case DeclKind::record: {
                auto field = [&](const Field& f) { return f.name.text + ": " + type_text(*f.type); };
                if (!has_comment_inside(d.range)) {
                    std::vector<Doc> fields;
                    for (const Field& f : d.fields) fields.emplace_back(field(f));
                    emit(one_line_or_each("record " + d.name.text, std::move(fields)), level);
                    break;
                }
                out_ += "record " + d.name.text + " ";
                braces(d.range, level, [&] {
                    items(d.fields, d.range.begin, level + 1, [&](const Field& f) { out_ += field(f) + ","; });
                });
                break;
            }
            case DeclKind::traits:
                out_ += "traits ";
                braces(d.range, level, [&] {
                    std::size_t i = 0;
                    items(d.fields, d.range.begin, level + 1, [&](const Field& f) {
                        out_ += f.name.text + ": " + type_text(*f.type);
                        if (!d.field_docs[i].empty()) out_ += " \"" + escape(d.field_docs[i]) + "\"";
                        out_ += ";";
                        ++i;
                    });
                });
                break;
            case DeclKind::input:
                out_ += "input " + d.name.text + ": " + type_text(*d.type);
                if (!d.doc.empty()) out_ += " \"" + escape(d.doc) + "\"";
                out_ += ";";
                break;
            case DeclKind::const_:
            case DeclKind::def:
                emit(assignment((d.kind == DeclKind::def ? "def " : "const ") + d.name.text +
                                    (d.type ? ": " + type_text(*d.type) : "") + " =",
                                *d.value) +
                         ";",
                     level);
                break;
            case DeclKind::fn: {
                std::vector<Doc> params;
                for (const Field& f : d.fields) params.emplace_back(f.name.text + ": " + type_text(*f.type));
                Doc head = "fn " + d.name.text + bracketed("(", std::move(params), ")");
                if (d.type) head += " -> " + type_text(*d.type);
                emit(assignment(std::move(head) + " =", *d.value) + ";", level);
                break;
            }
            case DeclKind::behaviour:
                out_ += "behaviour " + d.name.text + " \"" + escape(d.short_code) + "\"";
                if (!d.doc.empty()) out_ += " \"" + escape(d.doc) + "\"";
                out_ += ";";
                break;
            case DeclKind::value:
            case DeclKind::explanations:
            case DeclKind::governor:
                out_ += (d.kind == DeclKind::value          ? "value "
                         : d.kind == DeclKind::explanations ? "explanations "
                                                            : "governor ") +
                        d.name.text + " ";
                if (d.kind == DeclKind::explanations && !d.names.empty()) out_ += "for " + d.names[0].text + " ";
                if (d.kind == DeclKind::value && d.each && d.each_list) out_ += "for " + d.each->text + " in " + ExprPrinter{this}.flat(*d.each_list) + " ";
                braces(d.range, level, [&] { simple_list_body(d, level); });
                break;
            case DeclKind::character:
                out_ += "character " + d.name.text + " ";
                if (!d.doc.empty()) out_ += "\"" + escape(d.doc) + "\" ";
                braces(d.range, level, [&] { simple_list_body(d, level); });
                break;
            case DeclKind::rule: {
                out_ += fmt::format("rule {} \"{}\" ", d.rule_id, escape(d.doc));
                braces(d.range, level, [&] {
                    std::string names;
                    for (std::size_t i = 0; i < d.names.size(); ++i) names += (i ? ", " : "") + d.names[i].text;
                    if (d.value) {
                        Range when{d.range.file, d.value->range.begin, d.value->range.end};
                        item_start(when, d.range.begin, true, level + 1);
                        emit("when " + ex(*d.value) + ";", level + 1);
                        item_end(when);
                    }
                    Range effect{d.range.file, d.names.front().range.begin, d.names.back().range.end};
                    item_start(effect, d.value ? d.value->range.end : d.range.begin, !d.value, level + 1);
                    out_ += std::string(d.rule_mode == RuleMode::require ? "require " : "forbid ") + names + ";";
                    item_end(effect);
                    last_end_ = effect.end;
                    last_first_ = false;
                });
                break;
            }
            case DeclKind::knowledge:
                out_ += "knowledge " + d.name.text + " ";
                braces(d.range, level, [&] {
                    // Properties and features are printed in source order.
                    std::size_t pi = 0, fi = 0;
                    std::uint32_t prev = d.range.begin;
                    bool first = true;
                    while (pi < d.properties.size() || fi < d.features.size()) {
                        const bool take_property =
                            fi >= d.features.size() ||
                            (pi < d.properties.size() && d.properties[pi].range.begin < d.features[fi].range.begin);
                        const Range r = take_property ? d.properties[pi].range : d.features[fi].range;
                        item_start(r, prev, first, level + 1);
                        if (take_property) {
                            property(d.properties[pi++], level + 1);
                        } else {
                            const Feature& f = d.features[fi++];
                            Doc head = "feature " + f.name.text + ": " + f.kind.text;
                            if (f.transform) {
                                head += " " + f.transform->text;
                                if (!f.transform_args.empty())
                                    head += bracketed("(", ExprPrinter{this}.arg_docs(f.transform_args), ")");
                            }
                            if (f.column) head += " column \"" + escape(f.column->text) + "\"";
                            emit(assignment(std::move(head) + " =", *f.query) + ";", level + 1);
                        }
                        item_end(r);
                        prev = r.end;
                        first = false;
                    }
                    last_end_ = prev;
                    last_first_ = first;
                });
                break;
            case DeclKind::world:
                out_ += "world " + d.name.text + " ";
                braces(d.range, level, [&] { world_body(d, level + 1); });
                break;
            case DeclKind::scenario:
                out_ += "scenario " + d.name.text + " ";
                if (!d.doc.empty()) out_ += "\"" + escape(d.doc) + "\" ";
                braces(d.range, level, [&] {
                    items(d.items, d.range.begin, level + 1,
                          [&](const ScenarioItem& s) { scenario_item(s, level + 1); });
                });
                break;
            case DeclKind::catalogue:
                out_ += "catalogue " + d.name.text + " ";
                if (!d.doc.empty()) out_ += "\"" + escape(d.doc) + "\" ";
                braces(d.range, level, [&] {
                    items(d.entries, d.range.begin, level + 1, [&](const CatalogueItem& e) {
                        out_ += fmt::format("{}", e.id);
                        if (!e.doc.empty()) out_ += " \"" + escape(e.doc) + "\"";
                        out_ += ": \"" + escape_pattern(e.pattern) + "\";";
                    });
                });
                break;
            case DeclKind::table:
                out_ += "table " + d.name.text + " ";
                if (!d.doc.empty()) out_ += "\"" + escape(d.doc) + "\" ";
                braces(d.range, level, [&] { simple_list_body(d, level); });
                break;
            case DeclKind::allow:
                // A rule id as a number, like the rule's own (`rule 09` is rule 9).
                out_ += "allow " + d.name.text + " " + d.subject_kind.text + " " +
                        (d.subject_id ? std::to_string(*d.subject_id) : d.subject.text);
                if (d.reason) out_ += " \"" + escape(*d.reason) + "\"";
                out_ += ";";
                break;
        }
    }

    void world_body(const Decl& d, int level) {
        // Params, the step limit and agents, in source order.
        struct Entry {
            Range range;
            int kind;  // 0 param, 1 steps, 2 agent
            std::size_t index;
        };
        std::vector<Entry> entries;
        for (std::size_t i = 0; i < d.params.size(); ++i) entries.push_back({d.params[i].range, 0, i});
        if (d.steps) entries.push_back({d.steps->range, 1, 0});
        for (std::size_t i = 0; i < d.agents.size(); ++i) entries.push_back({d.agents[i].range, 2, i});
        std::sort(entries.begin(), entries.end(),
                  [](const Entry& a, const Entry& b) { return a.range.begin < b.range.begin; });
        std::uint32_t prev = d.range.begin;
        bool first = true;
        for (const Entry& e : entries) {
            item_start(e.range, prev, first, level);
            if (e.kind == 0) {
                const Param& p = d.params[e.index];
                emit(assignment("param " + p.name.text + ": " + type_text(*p.type) + " =",
                                *d.param_defaults[e.index]) +
                         ";",
                     level);
            } else if (e.kind == 1) {
                emit("steps " + ex(*d.steps) + ";", level);
            } else {
                agent(d.agents[e.index], level);
            }
            item_end(e.range);
            prev = e.range.end;
            first = false;
        }
        last_end_ = prev;
        last_first_ = first;
    }

    void scenario_item(const ScenarioItem& s, int level) {
        switch (s.kind) {
            case ScenarioItemKind::world:
                out_ += "world " + s.name.text + ";";
                break;
            case ScenarioItemKind::policy:
                out_ += "policy \"" + escape(s.text) + "\";";
                break;
            case ScenarioItemKind::character:
                out_ += "character " + s.name.text + ";";
                break;
            case ScenarioItemKind::set:
                emit(assignment("set " + s.name.text + " =", *s.value) + ";", level);
                break;
            case ScenarioItemKind::steps:
                emit("steps " + ex(*s.value) + ";", level);
                break;
            case ScenarioItemKind::expect:
                emit("expect " + ex(*s.value) + ";", level);
                break;
            case ScenarioItemKind::seed:
                emit("seed " + ex(*s.value) + ";", level);
                break;
        }
    }
};

}  // namespace

std::string format_module(const ast::Module& module, const SourceSet& sources, const FormatOptions& options) {
    return Printer(module, sources, options.width).run();
}

std::string format_expr(const ast::Expr& expr) { return ExprPrinter{}.flat(expr); }
std::string format_type(const ast::Type& type) { return ExprPrinter{}.type_text(type); }

}  // namespace ethos
