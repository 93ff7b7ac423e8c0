// `ethos dump --stage ast`: the tree as an S-expression, one declaration per line group.
#include <fmt/format.h>
#include <string>
#include <string_view>

#include "grammar/formatter.hpp"

namespace ethos {
namespace {

using namespace ast;

class Dumper {
public:
    Dumper(const SourceSet& sources, bool positions) : sources_(sources), positions_(positions) {}

    std::string at(Range r) const {
        if (!positions_) return {};
        const LineCol lc = sources_.file(r.file).line_col(r.begin);
        return fmt::format("@{}:{}", lc.line, lc.column);
    }

    // The pieces are appended to one string (not chained `operator+` on temporaries, which makes g++ 12 at -O3
    // report false -Wrestrict overlaps inside std::string::insert).
    std::string expr(const Expr& e) const {
        auto node = [&](std::string_view head, const std::string& body) {
            std::string s = "(";
            s += head;
            s += at(e.range);
            if (!body.empty()) {
                s += ' ';
                s += body;
            }
            s += ')';
            return s;
        };
        auto join = [&](const std::vector<ExprPtr>& xs) {
            std::string s;
            for (const auto& x : xs) {
                if (!s.empty()) s += ' ';
                s += expr(*x);
            }
            return s;
        };
        switch (e.kind) {
            case ExprKind::integer: return node("int", e.spelling);
            case ExprKind::number: return node("number", e.spelling);
            case ExprKind::string: {
                std::string s;
                for (const auto& p : e.parts) {
                    if (!s.empty()) s += ' ';
                    s += p.expr ? expr(*p.expr) : fmt::format("{:?}", p.text);
                }
                return node("string", s);
            }
            case ExprKind::boolean: return node("bool", e.bool_value ? "true" : "false");
            case ExprKind::none: return node("none", "");
            case ExprKind::name: return node("name", e.name.text);
            case ExprKind::unary: return node(e.op == "not" ? "not" : "neg", join(e.operands));
            case ExprKind::binary: return node(e.op, join(e.operands));
            case ExprKind::conditional: return node("if", join(e.operands));
            case ExprKind::let: return node("let", fmt::format("{} {}", e.name.text, join(e.operands)));
            case ExprKind::iterate: return node("iterate", fmt::format("{} {}", e.name.text, join(e.operands)));
            case ExprKind::match: {
                std::string s = expr(*e.operands[0]);
                for (const Arm& a : e.arms) {
                    s += " (arm";
                    for (const Pattern& p : a.patterns) {
                        s += ' ';
                        s += pattern(p);
                    }
                    s += ' ';
                    s += expr(*a.value);
                    s += ')';
                }
                return node("match", s);
            }
            case ExprKind::call: {
                std::string s = expr(*e.operands[0]);
                append_args(s, e.args);
                return node("call", s);
            }
            case ExprKind::reduce: {
                std::string s = fmt::format("{} {} {}", expr(*e.operands[0]), e.name.text, expr(*e.operands[1]));
                if (e.where) {
                    s += " (where ";
                    s += expr(*e.where);
                    s += ')';
                }
                s += ' ';
                s += expr(*e.operands[2]);
                return node("reduce", s);
            }
            case ExprKind::field: return node("field", fmt::format("{} {}", expr(*e.operands[0]), e.name.text));
            case ExprKind::index: return node("index", join(e.operands));
            case ExprKind::list: return node("list", join(e.operands));
        }
        return {};
    }

    // ` label:value` for each argument, appended to `s`.
    void append_args(std::string& s, const std::vector<Arg>& args) const {
        for (const Arg& a : args) {
            s += ' ';
            if (a.label) {
                s += a.label->text;
                s += ':';
            }
            s += expr(*a.value);
        }
    }

    std::string pattern(const Pattern& p) const {
        switch (p.kind) {
            case PatternKind::wildcard: return "_";
            case PatternKind::none: return "none";
            case PatternKind::literal: return expr(*p.literal);
            case PatternKind::path: return dotted(p.path);
        }
        return {};
    }

    static std::string dotted(const std::vector<Name>& names) {
        std::string s;
        for (const auto& n : names) {
            if (!s.empty()) s += '.';
            s += n.text;
        }
        return s;
    }

    std::string type(const Type& t) const { return fmt::format("(type{} {})", at(t.range), format_type(t)); }

    std::string stmts(const std::vector<StmtPtr>& body, int level) const {
        std::string s;
        for (const auto& st : body) {
            s += '\n';
            s.append(static_cast<std::size_t>(level * 2), ' ');
            s += stmt(*st, level);
        }
        return s;
    }

    std::string stmt(const Stmt& s, int level) const {
        const std::string here = at(s.range);
        switch (s.kind) {
            case StmtKind::let:
                return fmt::format("(let{} {}{}{} {})", here, s.name.text, s.type ? " " : "", s.type ? type(*s.type) : "",
                                   expr(*s.value));
            case StmtKind::assign:
            {
                std::string place = s.place.empty() ? std::string() : s.place[0].text;
                // Appended by format, not `"[" + string&&`: g++ 12 -O3 warns falsely (-Wrestrict) on that.
                for (std::size_t i = 1; i < s.place.size(); ++i) {
                    if (i < s.place_index.size() && s.place_index[i])
                        place += fmt::format("[{}]", expr(*s.place_index[i]));
                    else
                        place += fmt::format(".{}", s.place[i].text);
                }
                return fmt::format("(assign{} {} {} {})", here, place, s.op, expr(*s.value));
            }
            case StmtKind::if_: {
                std::string out = "(if" + here;
                for (const Branch& b : s.branches) {
                    out += '\n';
                    out.append(static_cast<std::size_t>(level * 2 + 2), ' ');
                    out += "(branch ";
                    out += b.condition ? expr(*b.condition) : "else";
                    out += stmts(b.body, level + 2);
                    out += ')';
                }
                out += ')';
                return out;
            }
            case StmtKind::for_:
                return fmt::format("(for{} {} {}{})", here, s.name.text, expr(*s.value), stmts(s.body, level + 1));
            case StmtKind::propose: return fmt::format("(propose{} {})", here, expr(*s.value));
            case StmtKind::end: return fmt::format("(end{} {})", here, expr(*s.value));
            case StmtKind::expr: return fmt::format("(do{} {})", here, expr(*s.value));
        }
        return {};
    }

    std::string properties(const std::vector<Property>& ps) const {
        std::string s;
        for (const auto& p : ps) s += fmt::format("\n  ({}{} {})", p.key.text, at(p.range), expr(*p.value));
        return s;
    }

    std::string decl(const Decl& d) const {
        static const char* kinds[] = {"import", "enum", "record", "input", "const", "def", "fn", "behaviour", "value",
                                      "rule", "traits", "character", "knowledge", "explanations", "governor", "world",
                                      "scenario", "catalogue", "table", "allow"};
        // A rule's id is a number: `rule 09` and `rule 9` are the same rule (the formatter writes 9).
        const std::string name = d.kind == DeclKind::rule ? std::to_string(d.rule_id) : d.name.text;
        std::string s = fmt::format("({}{} {}", kinds[static_cast<int>(d.kind)], at(d.range), name);
        if (d.alias) {
            s += " as ";
            s += d.alias->text;
        }
        for (const auto& m : d.members) {
            s += "\n  (member ";
            s += m.name.text;
            if (m.code) s += fmt::format(" {}", *m.code);
            if (m.label) s += fmt::format(" {:?}", *m.label);
            s += ')';
        }
        for (const auto& f : d.fields) s += fmt::format("\n  (field {} {})", f.name.text, type(*f.type));
        if (!d.doc.empty()) s += fmt::format(" {:?}", d.doc);
        if (!d.short_code.empty()) s += fmt::format(" {:?}", d.short_code);
        if (d.type) {
            s += ' ';
            s += type(*d.type);
        }
        if (d.kind == DeclKind::rule) {
            s += d.rule_mode == RuleMode::require ? " require" : " forbid";
            for (const auto& n : d.names) {
                s += ' ';
                s += n.text;
            }
        }
        if (d.value) {
            s += ' ';
            s += expr(*d.value);
        }
        if (d.each && d.each_list) s += fmt::format(" (for {} {})", d.each->text, expr(*d.each_list));
        s += properties(d.properties);
        for (const auto& f : d.features) {
            s += fmt::format("\n  (feature {} {}", f.name.text, f.kind.text);
            if (f.transform) {
                s += ' ';
                s += f.transform->text;
            }
            append_args(s, f.transform_args);
            if (f.column) s += fmt::format(" (column {:?})", f.column->text);
            s += ' ';
            s += expr(*f.query);
            s += ')';
        }
        for (std::size_t i = 0; i < d.params.size(); ++i)
            s += fmt::format("\n  (param {} {} {})", d.params[i].name.text, type(*d.params[i].type),
                             expr(*d.param_defaults[i]));
        if (d.steps) s += fmt::format("\n  (steps {})", expr(*d.steps));
        for (const Agent& a : d.agents) {
            s += fmt::format("\n  ({}{} {:?}", a.sink ? "sink " : "agent ", a.name.text, a.id);
            if (a.receives) s += fmt::format(" (receives {})", type(*a.receives));
            for (const Var& v : a.vars)
                s += fmt::format("\n    (var {} {} {})", v.name.text, type(*v.type), expr(*v.init));
            for (const Handler& h : a.handlers) s += fmt::format("\n    (on {}{})", h.event.text, stmts(h.body, 3));
            s += ')';
        }
        for (const CatalogueItem& e : d.entries)
            s += fmt::format("\n  (entry{} {}{} {:?})", at(e.range), e.id, e.doc.empty() ? "" : fmt::format(" {:?}", e.doc),
                             e.pattern);
        for (const auto& item : d.items) {
            static const char* names[] = {"world", "policy", "character", "set", "steps", "expect", "seed"};
            s += fmt::format("\n  ({}{} {}", names[static_cast<int>(item.kind)], at(item.range),
                             item.kind == ScenarioItemKind::policy ? fmt::format("{:?}", item.text) : item.name.text);
            if (item.value) {
                s += ' ';
                s += expr(*item.value);
            }
            s += ')';
        }
        s += ')';
        return s;
    }

private:
    const SourceSet& sources_;
    bool positions_;
};

}  // namespace

std::string dump_ast(const ast::Module& module, const SourceSet& sources, bool positions) {
    Dumper d(sources, positions);
    std::string out;
    for (const auto& decl : module.decls) {
        out += d.decl(decl);
        out += '\n';
    }
    return out;
}

}  // namespace ethos
