// `ethos dump --stage ast`: the tree as an S-expression, one declaration per line group.
#include <fmt/format.h>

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

    std::string expr(const Expr& e) const {
        auto node = [&](std::string head, std::string body) {
            return "(" + head + at(e.range) + (body.empty() ? "" : " " + body) + ")";
        };
        auto join = [&](const std::vector<ExprPtr>& xs) {
            std::string s;
            for (const auto& x : xs) s += (s.empty() ? "" : " ") + expr(*x);
            return s;
        };
        switch (e.kind) {
            case ExprKind::integer: return node("int", e.spelling);
            case ExprKind::number: return node("number", e.spelling);
            case ExprKind::string: {
                std::string s;
                for (const auto& p : e.parts)
                    s += (s.empty() ? "" : " ") + (p.expr ? expr(*p.expr) : fmt::format("{:?}", p.text));
                return node("string", s);
            }
            case ExprKind::boolean: return node("bool", e.bool_value ? "true" : "false");
            case ExprKind::none: return node("none", "");
            case ExprKind::name: return node("name", e.name.text);
            case ExprKind::unary: return node(e.op == "not" ? "not" : "neg", join(e.operands));
            case ExprKind::binary: return node(e.op, join(e.operands));
            case ExprKind::conditional: return node("if", join(e.operands));
            case ExprKind::let: return node("let", e.name.text + " " + join(e.operands));
            case ExprKind::match: {
                std::string s = expr(*e.operands[0]);
                for (const Arm& a : e.arms) {
                    s += " (arm";
                    for (const Pattern& p : a.patterns) s += " " + pattern(p);
                    s += " " + expr(*a.value) + ")";
                }
                return node("match", s);
            }
            case ExprKind::call: {
                std::string s = expr(*e.operands[0]);
                for (const Arg& a : e.args) s += " " + (a.label ? a.label->text + ":" : "") + expr(*a.value);
                return node("call", s);
            }
            case ExprKind::reduce:
                return node("reduce", expr(*e.operands[0]) + " " + e.name.text + " " + expr(*e.operands[1]) +
                                          (e.where ? " (where " + expr(*e.where) + ")" : "") + " " + expr(*e.operands[2]));
            case ExprKind::field: return node("field", expr(*e.operands[0]) + " " + e.name.text);
            case ExprKind::index: return node("index", join(e.operands));
            case ExprKind::list: return node("list", join(e.operands));
        }
        return {};
    }

    std::string pattern(const Pattern& p) const {
        switch (p.kind) {
            case PatternKind::wildcard: return "_";
            case PatternKind::none: return "none";
            case PatternKind::literal: return expr(*p.literal);
            case PatternKind::path: {
                std::string s;
                for (const auto& n : p.path) s += (s.empty() ? "" : ".") + n.text;
                return s;
            }
        }
        return {};
    }

    std::string type(const Type& t) const {
        std::string s = format_type(t);
        return "(type" + at(t.range) + " " + s + ")";
    }

    std::string stmts(const std::vector<StmtPtr>& body, int level) const {
        std::string s;
        for (const auto& st : body) s += "\n" + std::string(static_cast<std::size_t>(level * 2), ' ') + stmt(*st, level);
        return s;
    }

    std::string stmt(const Stmt& s, int level) const {
        const std::string here = at(s.range);
        switch (s.kind) {
            case StmtKind::let: return "(let" + here + " " + s.name.text + (s.type ? " " + type(*s.type) : "") + " " + expr(*s.value) + ")";
            case StmtKind::assign: {
                std::string place;
                for (const auto& n : s.place) place += (place.empty() ? "" : ".") + n.text;
                return "(assign" + here + " " + place + " " + s.op + " " + expr(*s.value) + ")";
            }
            case StmtKind::if_: {
                std::string out = "(if" + here;
                for (const Branch& b : s.branches)
                    out += "\n" + std::string(static_cast<std::size_t>(level * 2 + 2), ' ') + "(branch " +
                           (b.condition ? expr(*b.condition) : "else") + stmts(b.body, level + 2) + ")";
                return out + ")";
            }
            case StmtKind::for_: return "(for" + here + " " + s.name.text + " " + expr(*s.value) + stmts(s.body, level + 1) + ")";
            case StmtKind::propose: return "(propose" + here + " " + expr(*s.value) + ")";
            case StmtKind::expr: return "(do" + here + " " + expr(*s.value) + ")";
        }
        return {};
    }

    std::string properties(const std::vector<Property>& ps) const {
        std::string s;
        for (const auto& p : ps) s += "\n  (" + p.key.text + at(p.range) + " " + expr(*p.value) + ")";
        return s;
    }

    std::string decl(const Decl& d) const {
        static const char* kinds[] = {"import", "enum", "record", "input", "const", "def", "fn", "behaviour", "value",
                                      "rule", "traits", "character", "knowledge", "explanations", "governor", "world",
                                      "scenario", "catalogue", "table"};
        // A rule's id is a number: `rule 09` and `rule 9` are the same rule (the formatter writes 9).
        const std::string name = d.kind == DeclKind::rule ? std::to_string(d.rule_id) : d.name.text;
        std::string s = std::string("(") + kinds[static_cast<int>(d.kind)] + at(d.range) + " " + name;
        if (d.alias) s += " as " + d.alias->text;
        for (const auto& m : d.members)
            s += "\n  (member " + m.name.text + (m.code ? fmt::format(" {}", *m.code) : "") +
                 (m.label ? fmt::format(" {:?}", *m.label) : "") + ")";
        for (const auto& f : d.fields) s += "\n  (field " + f.name.text + " " + type(*f.type) + ")";
        if (!d.doc.empty()) s += fmt::format(" {:?}", d.doc);
        if (!d.short_code.empty()) s += fmt::format(" {:?}", d.short_code);
        if (d.type) s += " " + type(*d.type);
        if (d.kind == DeclKind::rule) {
            s += d.rule_mode == RuleMode::require ? " require" : " forbid";
            for (const auto& n : d.names) s += " " + n.text;
        }
        if (d.value) s += " " + expr(*d.value);
        s += properties(d.properties);
        for (const auto& f : d.features) {
            s += "\n  (feature " + f.name.text + " " + f.kind.text + (f.transform ? " " + f.transform->text : "");
            for (const Arg& a : f.transform_args) s += " " + (a.label ? a.label->text + ":" : "") + expr(*a.value);
            s += " " + expr(*f.query) + ")";
        }
        for (std::size_t i = 0; i < d.params.size(); ++i)
            s += "\n  (param " + d.params[i].name.text + " " + type(*d.params[i].type) + " " + expr(*d.param_defaults[i]) + ")";
        if (d.steps) s += "\n  (steps " + expr(*d.steps) + ")";
        for (const Agent& a : d.agents) {
            s += std::string("\n  (") + (a.sink ? "sink " : "agent ") + a.name.text + fmt::format(" {:?}", a.id);
            if (a.receives) s += " (receives " + type(*a.receives) + ")";
            for (const Var& v : a.vars) s += "\n    (var " + v.name.text + " " + type(*v.type) + " " + expr(*v.init) + ")";
            for (const Handler& h : a.handlers) s += "\n    (on " + h.event.text + stmts(h.body, 3) + ")";
            s += ")";
        }
        for (const CatalogueItem& e : d.entries)
            s += fmt::format("\n  (entry{} {}{} {:?})", at(e.range), e.id, e.doc.empty() ? "" : fmt::format(" {:?}", e.doc),
                             e.pattern);
        for (const auto& item : d.items) {
            static const char* names[] = {"world", "policy", "character", "set", "steps", "expect"};
            s += std::string("\n  (") + names[static_cast<int>(item.kind)] + at(item.range) + " " +
                 (item.kind == ScenarioItemKind::policy ? fmt::format("{:?}", item.text) : item.name.text) +
                 (item.value ? " " + expr(*item.value) : "") + ")";
        }
        return s + ")";
    }

private:
    const SourceSet& sources_;
    bool positions_;
};

}  // namespace

std::string dump_ast(const ast::Module& module, const SourceSet& sources, bool positions) {
    Dumper d(sources, positions);
    std::string out;
    for (const auto& decl : module.decls) out += d.decl(decl) + "\n";
    return out;
}

}  // namespace ethos
