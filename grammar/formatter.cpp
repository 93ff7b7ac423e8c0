#include "grammar/formatter.hpp"

#include <fmt/format.h>
#include <algorithm>

namespace ethos {
namespace {

using namespace ast;

constexpr int indent_width = 4;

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

// Where the layout printer keeps comments; expressions ask it only around match arms, the one
// multi-line expression.
struct CommentHook {
    virtual ~CommentHook() = default;
    // The comment lines (indented, each ending in a line break) that start before `offset`.
    virtual std::string before(std::uint32_t offset, int level) = 0;
    // ` // …` when a comment follows `end` on the same source line, else "".
    virtual std::string trailing(std::uint32_t end) = 0;
};

struct ExprPrinter {
    CommentHook* hook = nullptr;

    std::string operand(const Expr& e, int min_prec, int level) {
        std::string s = expr_text(e, level);
        return prec(e) < min_prec ? "(" + s + ")" : s;
    }

    std::string string_text(const std::vector<StringPart>& parts, int level) {
        std::string out = "\"";
        for (const StringPart& p : parts) out += p.expr ? "{" + expr_text(*p.expr, level) + "}" : escape(p.text);
        return out + "\"";
    }

    std::string args_text(const std::vector<Arg>& args, int level) {
        std::string out;
        for (std::size_t i = 0; i < args.size(); ++i) {
            if (i) out += ", ";
            if (args[i].label) out += args[i].label->text + ": ";
            out += expr_text(*args[i].value, level);
        }
        return out;
    }

    std::string pattern_text(const Pattern& p, int level) {
        switch (p.kind) {
            case PatternKind::wildcard:
                return "_";
            case PatternKind::none:
                return "none";
            case PatternKind::literal:
                return expr_text(*p.literal, level);
            case PatternKind::path: {
                std::string out;
                for (std::size_t i = 0; i < p.path.size(); ++i) out += (i ? "." : "") + p.path[i].text;
                return out;
            }
        }
        return {};
    }

    std::string expr_text(const Expr& e, int level) {
        switch (e.kind) {
            case ExprKind::integer:
            case ExprKind::number:
                return e.spelling;
            case ExprKind::string:
                return string_text(e.parts, level);
            case ExprKind::boolean:
                return e.bool_value ? "true" : "false";
            case ExprKind::none:
                return "none";
            case ExprKind::name:
                return e.name.text;
            case ExprKind::unary: {
                if (e.op == "not") return "not " + operand(*e.operands[0], p_not, level);
                std::string inner = operand(*e.operands[0], p_unary, level);
                return (inner.starts_with("-") ? "- " : "-") + inner;
            }
            case ExprKind::binary: {
                const int p = binary_prec(e.op);
                const int left = p == p_compare ? p + 1 : p;
                return operand(*e.operands[0], left, level) + " " + e.op + " " + operand(*e.operands[1], p + 1, level);
            }
            case ExprKind::conditional:
                return "if " + expr_text(*e.operands[0], level) + " then " + expr_text(*e.operands[1], level) +
                       " else " + expr_text(*e.operands[2], level);
            case ExprKind::let:
                return "let " + e.name.text + " = " + expr_text(*e.operands[0], level) + " in " +
                       expr_text(*e.operands[1], level);
            case ExprKind::match: {
                std::string out = "match " + expr_text(*e.operands[0], level) + " {\n";
                for (const Arm& arm : e.arms) {
                    if (hook) out += hook->before(arm.range.begin, level + 1);
                    out += pad(level + 1);
                    for (std::size_t i = 0; i < arm.patterns.size(); ++i)
                        out += (i ? " | " : "") + pattern_text(arm.patterns[i], level + 1);
                    out += " => " + expr_text(*arm.value, level + 1) + ",";
                    if (hook) out += hook->trailing(arm.range.end);
                    out += "\n";
                }
                if (hook) out += hook->before(e.range.end, level + 1);
                return out + pad(level) + "}";
            }
            case ExprKind::call:
                return operand(*e.operands[0], p_postfix, level) + "(" + args_text(e.args, level) + ")";
            case ExprKind::reduce: {
                std::string out = operand(*e.operands[0], p_postfix, level) + "(" + e.name.text + " in " +
                                  expr_text(*e.operands[1], level);
                if (e.where) out += " where " + expr_text(*e.where, level);
                return out + ": " + expr_text(*e.operands[2], level) + ")";
            }
            case ExprKind::field:
                return operand(*e.operands[0], p_postfix, level) + "." + e.name.text;
            case ExprKind::index:
                return operand(*e.operands[0], p_postfix, level) + "[" + expr_text(*e.operands[1], level) + "]";
            case ExprKind::list: {
                std::string out = "[";
                for (std::size_t i = 0; i < e.operands.size(); ++i)
                    out += (i ? ", " : "") + expr_text(*e.operands[i], level);
                return out + "]";
            }
        }
        return {};
    }

    std::string type_text(const Type& t, int level) {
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
                out = "list<" + type_text(*t.element, level) + ">";
                break;
            case TypeKind::named:
                out = t.name.text;
                break;
        }
        if (t.lo) out += " in [" + expr_text(*t.lo, level) + ", " + expr_text(*t.hi, level) + "]";
        if (t.optional) out += "?";
        return out;
    }
};

// ---------------------------------------------------------------- the layout printer

class Printer : CommentHook {
public:
    Printer(const Module& m, const SourceSet& sources) : m_(m), text_(sources.file(m.file).text()) {}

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
        return out_;
    }

private:
    const Module& m_;
    std::string_view text_;
    std::string out_;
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

    // Prints every pending comment that starts before `offset`, each on its own line.
    void flush_comments(std::uint32_t offset, int level, std::uint32_t prev_end, bool first) {
        while (next_comment_ < m_.comments.size() && m_.comments[next_comment_].range.begin < offset) {
            const Comment& c = m_.comments[next_comment_++];
            if (!first && blank_between(prev_end, c.range.begin)) out_ += "\n";
            out_ += pad(level) + std::string(comment_text(c)) + "\n";
            prev_end = c.range.end;
            first = false;
        }
        last_end_ = prev_end;
        last_first_ = first;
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
                out_ += " " + std::string(comment_text(c));
                ++next_comment_;
            }
        }
        out_ += "\n";
    }

    // `{`, the items printed by `body`, pending comments, `}`.
    template <typename Body>
    void braces(Range whole, int level, Body body) {
        out_ += "{\n";
        body();
        flush_comments(whole.end, level + 1, last_end_, last_first_);
        out_ += pad(level) + "}";
    }

    // A list of items in a body; each knows its range and prints itself after the indentation.
    template <typename Items, typename Print>
    void items(const Items& list, std::uint32_t body_begin, int level, Print print) {
        std::uint32_t prev = body_begin;
        bool first = true;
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

    std::string ex(const Expr& e, int level) {
        ExprPrinter p{this};
        return p.expr_text(e, level);
    }
    std::string type_text(const Type& t, int level) { return ExprPrinter{}.type_text(t, level); }
    std::string args_text(const std::vector<Arg>& args, int level) {
        ExprPrinter p{this};
        return p.args_text(args, level);
    }

    std::string before(std::uint32_t offset, int level) override {
        const std::size_t mark = out_.size();
        flush_comments(offset, level, last_end_, last_first_);
        std::string lines = out_.substr(mark);
        out_.resize(mark);
        return lines;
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

    void property(const Property& p, int level) { out_ += p.key.text + ": " + ex(*p.value, level) + ";"; }

    void block(const std::vector<StmtPtr>& body, Range whole, int level) {
        if (body.empty() && !has_comment_inside(whole)) {
            out_ += "{}";
            return;
        }
        braces(whole, level,
               [&] { items(body, whole.begin, level + 1, [&](const StmtPtr& s) { stmt(*s, level + 1); }); });
    }

    bool has_comment_inside(Range r) const {
        return next_comment_ < m_.comments.size() && m_.comments[next_comment_].range.begin < r.end;
    }

    void stmt(const Stmt& s, int level) {
        switch (s.kind) {
            case StmtKind::let:
                out_ += "let " + s.name.text + (s.type ? ": " + type_text(*s.type, level) : "") + " = " +
                        ex(*s.value, level) + ";";
                break;
            case StmtKind::assign: {
                std::string place;
                for (std::size_t i = 0; i < s.place.size(); ++i) place += (i ? "." : "") + s.place[i].text;
                out_ += place + " " + s.op + " " + ex(*s.value, level) + ";";
                break;
            }
            case StmtKind::if_:
                for (std::size_t i = 0; i < s.branches.size(); ++i) {
                    const Branch& b = s.branches[i];
                    if (i) out_ += " else ";
                    if (b.condition) out_ += "if " + ex(*b.condition, level) + " ";
                    block(b.body, b.range, level);
                }
                break;
            case StmtKind::for_:
                out_ += "for " + s.name.text + " in " + ex(*s.value, level) + " ";
                block(s.body, s.range, level);
                break;
            case StmtKind::propose:
                out_ += "propose " + ex(*s.value, level) + ";";
                break;
            case StmtKind::expr:
                out_ += ex(*s.value, level) + ";";
                break;
        }
    }

    void agent(const Agent& a, int level) {
        out_ += (a.sink ? "sink " : "agent ") + a.name.text + " \"" + escape(a.id) + "\"";
        if (a.receives) out_ += " receives " + type_text(*a.receives, level);
        if (a.sink) {
            out_ += ";";
            return;
        }
        out_ += " ";
        braces(a.range, level, [&] {
            // Canonical order: variables first, then handlers.
            items(a.vars, a.range.begin, level + 1, [&](const Var& v) {
                out_ +=
                    "var " + v.name.text + ": " + type_text(*v.type, level + 1) + " = " + ex(*v.init, level + 1) + ";";
            });
            const std::uint32_t after_vars = a.vars.empty() ? a.range.begin : a.vars.back().range.end;
            items(a.handlers, after_vars, level + 1, [&](const Handler& h) {
                out_ += "on " + h.event.text + " ";
                block(h.body, h.range, level + 1);
            });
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
            case DeclKind::enum_:
                out_ += "enum " + d.name.text + " ";
                braces(d.range, level, [&] {
                    items(d.members, d.range.begin, level + 1, [&](const EnumMember& m) {
                        out_ += m.name.text;
                        if (m.code) out_ += fmt::format(" = {}", *m.code);
                        if (m.label) out_ += " \"" + escape(*m.label) + "\"";
                        out_ += ",";
                    });
                });
                break;
            case DeclKind::record:
                out_ += "record " + d.name.text + " ";
                braces(d.range, level, [&] {
                    items(d.fields, d.range.begin, level + 1,
                          [&](const Field& f) { out_ += f.name.text + ": " + type_text(*f.type, level + 1) + ","; });
                });
                break;
            case DeclKind::traits:
                out_ += "traits ";
                braces(d.range, level, [&] {
                    std::size_t i = 0;
                    items(d.fields, d.range.begin, level + 1, [&](const Field& f) {
                        out_ += f.name.text + ": " + type_text(*f.type, level + 1);
                        if (!d.field_docs[i].empty()) out_ += " \"" + escape(d.field_docs[i]) + "\"";
                        out_ += ";";
                        ++i;
                    });
                });
                break;
            case DeclKind::input:
                out_ += "input " + d.name.text + ": " + type_text(*d.type, level);
                if (!d.doc.empty()) out_ += " \"" + escape(d.doc) + "\"";
                out_ += ";";
                break;
            case DeclKind::const_:
            case DeclKind::def:
                out_ += (d.kind == DeclKind::def ? "def " : "const ") + d.name.text;
                if (d.type) out_ += ": " + type_text(*d.type, level);
                out_ += " = " + ex(*d.value, level) + ";";
                break;
            case DeclKind::fn: {
                out_ += "fn " + d.name.text + "(";
                for (std::size_t i = 0; i < d.fields.size(); ++i)
                    out_ += (i ? ", " : "") + d.fields[i].name.text + ": " + type_text(*d.fields[i].type, level);
                out_ += ")";
                if (d.type) out_ += " -> " + type_text(*d.type, level);
                out_ += " = " + ex(*d.value, level) + ";";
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
                        out_ += "when " + ex(*d.value, level + 1) + ";";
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
                            out_ += "feature " + f.name.text + ": " + f.kind.text;
                            if (f.transform) {
                                out_ += " " + f.transform->text;
                                if (!f.transform_args.empty())
                                    out_ += "(" + args_text(f.transform_args, level + 1) + ")";
                            }
                            out_ += " = " + ex(*f.query, level + 1) + ";";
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
                out_ += "param " + p.name.text + ": " + type_text(*p.type, level) + " = " +
                        ex(*d.param_defaults[e.index], level) + ";";
            } else if (e.kind == 1) {
                out_ += "steps " + ex(*d.steps, level) + ";";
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
                out_ += "set " + s.name.text + " = " + ex(*s.value, level) + ";";
                break;
            case ScenarioItemKind::steps:
                out_ += "steps " + ex(*s.value, level) + ";";
                break;
            case ScenarioItemKind::expect:
                out_ += "expect " + ex(*s.value, level) + ";";
                break;
        }
    }
};

}  // namespace

std::string format_module(const ast::Module& module, const SourceSet& sources) {
    return Printer(module, sources).run();
}

std::string format_expr(const ast::Expr& expr) { return ExprPrinter{}.expr_text(expr, 0); }
std::string format_type(const ast::Type& type) { return ExprPrinter{}.type_text(type, 0); }

}  // namespace ethos
