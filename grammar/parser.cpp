// Parsing in two steps: PEGTL builds a parse tree of the selected rules, then `Builder` turns that
// tree into the typed AST of ast.hpp. Comments are collected by an action on the side.
#include "grammar/parser.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <tao/pegtl/contrib/analyze.hpp>
#include <tao/pegtl/contrib/parse_tree.hpp>

#include "grammar/errors.hpp"
#include "grammar/grammar.hpp"
#include "grammar/utf8.hpp"

namespace ethos {
namespace {

namespace g = grammar;
namespace pegtl = tao::pegtl;
using Node = pegtl::parse_tree::node;

// ---------------------------------------------------------------- parse tree selection

// A precedence level with a single operand is only that operand (the builder reads it so): it is
// replaced by its child as soon as it is made, so that a value in a long list keeps one node, not
// one per level of precedence. Unlike PEGTL's fold_one, a level with several operands keeps its
// content, whose end is the expression's range.
struct fold_single : pegtl::parse_tree::apply<fold_single> {
    template <typename N, typename... States>
    static void transform(std::unique_ptr<N>& n, States&&...) noexcept {
        if (n->children.size() == 1) n = std::move(n->children.front());
    }
};

template <typename Rule>
using selector = pegtl::parse_tree::selector<
    Rule,
    fold_single::on<g::coalesce, g::or_expr, g::and_expr, g::compare, g::sum, g::product, g::postfix>,
    pegtl::parse_tree::store_content::on<
        // tokens
        g::identifier, g::name, g::integer_lit, g::number_lit, g::string_lit, g::doc_string, g::short_code,
        g::rule_text, g::agent_id, g::policy_path, g::str_text, g::str_escape, g::str_interp, g::kw_true,
        g::kw_false, g::kw_none, g::op_cmp, g::op_add, g::op_mul, g::op_neg, g::op_not, g::assign_op,
        g::kw_forbid, g::kw_require, g::rule_id,
        // types
        g::type, g::type_list, g::type_ranged, g::type_range, g::kw_number, g::kw_int, g::kw_bool, g::kw_string,
        g::kw_dist, g::kw_bin, g::kw_behaviour_type, g::type_named, g::type_optional,
        // expressions
        g::expr, g::if_expr, g::let_expr, g::iterate_expr, g::not_apply, g::neg_expr, g::field_suffix, g::call_suffix,
        g::index_suffix, g::reduce_args, g::reduce_where, g::call_arg, g::arg_label, g::list_lit, g::match_expr,
        g::match_arm, g::pattern, g::pattern_path, g::pattern_neg,
        // statements
        g::block, g::let_stmt, g::assign_stmt, g::place, g::place_index, g::if_stmt, g::else_branch, g::else_if, g::for_stmt,
        g::propose_stmt, g::end_stmt, g::expr_stmt,
        // declarations
        g::import_decl, g::dotted, g::import_alias, g::enum_decl, g::enum_member, g::member_code, g::record_decl,
        g::field_decl, g::input_decl, g::const_decl, g::def_decl, g::type_annotation, g::fn_decl, g::fn_param,
        g::fn_return, g::behaviour_decl, g::property, g::value_for, g::value_decl, g::rule_decl, g::rule_when, g::rule_effect,
        g::traits_decl, g::trait_item, g::character_decl, g::feature_decl, g::feature_kind, g::feature_transform, g::feature_column,
        g::knowledge_decl, g::explanations_for, g::explanations_decl, g::governor_decl, g::world_decl, g::param_decl, g::steps_item,
        g::agent_decl, g::receives, g::var_decl, g::handler, g::handler_event, g::sink_decl, g::scenario_decl,
        g::scen_world, g::scen_policy, g::scen_character, g::scen_set, g::scen_steps, g::scen_expect, g::scen_seed,
        g::catalogue_decl, g::catalogue_entry, g::entry_id, g::entry_pattern, g::pattern_text, g::table_decl,
        g::allow_decl, g::allow_code, g::allow_kind, g::allow_reason>>;

// Comments are recorded by offset: backtracking can match the same comment more than once.
struct CommentLog {
    std::map<std::uint32_t, std::uint32_t> spans;  // begin → end
};

template <typename Rule>
struct comment_action : pegtl::nothing<Rule> {};

template <>
struct comment_action<g::comment> {
    template <typename ActionInput, typename... States>
    static void apply(const ActionInput& in, CommentLog& log, States&&...) {
        log.spans[static_cast<std::uint32_t>(in.position().byte)] =
            static_cast<std::uint32_t>(in.position().byte + in.size());
    }
};

// ---------------------------------------------------------------- parse tree → AST

class Builder {
public:
    Builder(std::uint32_t file, Diagnostics& diags, ast::NodeCounts& next) : file_(file), diags_(diags), next_(next) {}

    Range range(const Node& n) const {
        return {file_, static_cast<std::uint32_t>(n.m_begin.byte), static_cast<std::uint32_t>(n.m_end.byte)};
    }

    ast::Module module(const Node& root) {
        ast::Module m;
        m.file = file_;
        bool declared = false;
        for (const auto& child : root.children) {
            m.decls.push_back(decl(*child));
            const ast::Decl& d = m.decls.back();
            if (d.kind != ast::DeclKind::import) declared = true;
            else if (declared)
                diags_.error("E0106", d.range, "imports come before the declarations of a file",
                             "move this import to the top, so that a reader sees what the file builds on");
        }
        return m;
    }

private:
    std::uint32_t file_;
    Diagnostics& diags_;
    ast::NodeCounts& next_;   // the next id of each kind of node

    static const Node& at(const Node& n, std::size_t i) { return *n.children.at(i); }

    template <typename T>
    static const Node* find(const Node& n) {
        for (const auto& c : n.children)
            if (c->is_type<T>()) return c.get();
        return nullptr;
    }

    ast::Name name(const Node& n) {
        if (n.string_view().size() > g::max_identifier)
            diags_.error("E0104", range(n),
                         fmt::format("this name is {} characters long; the limit is {}", n.string_view().size(), g::max_identifier));
        return {n.string(), range(n)};
    }

    static bool is_expr(const Node& n) { return n.is_type<g::expr>(); }

    // ------------------------------------------------ literals

    std::string string_text(const Node& n) {
        std::string out;
        for (const auto& part : string_parts(n)) {
            if (part.expr) {
                diags_.error("E0103", part.expr->range, "interpolation is not allowed here",
                             "write `\\{` for a literal brace");
            } else {
                out += part.text;
            }
        }
        return out;
    }

    std::vector<ast::StringPart> string_parts(const Node& n) {
        std::vector<ast::StringPart> parts;
        auto add_text = [&](std::string_view s) {
            if (parts.empty() || parts.back().expr) parts.push_back({});
            parts.back().text += s;
        };
        for (const auto& c : n.children) {
            if (c->is_type<g::str_text>()) {
                add_text(c->string_view());
            } else if (c->is_type<g::str_escape>()) {
                const char e = c->string_view()[1];
                add_text(e == 'n' ? "\n" : e == 't' ? "\t" : std::string_view(&e, 1));
            } else {  // str_interp
                ast::StringPart p;
                p.expr = expr(at(*c, 0));
                parts.push_back(std::move(p));
            }
        }
        return parts;
    }

    ast::ExprPtr literal(const Node& n) {
        auto e = std::make_unique<ast::Expr>();
        e->id = next_.exprs++;
        e->range = range(n);
        if (n.is_type<g::integer_lit>()) {
            e->kind = ast::ExprKind::integer;
            e->spelling = n.string();
            const auto sv = n.string_view();
            const auto [ptr, ec] = std::from_chars(sv.data(), sv.data() + sv.size(), e->int_value);
            if (ec != std::errc() || ptr != sv.data() + sv.size())
                diags_.error("E0102", e->range, fmt::format("integer literal `{}` does not fit in 64 bits", sv),
                             "write it as a number, e.g. `1e19`");
        } else if (n.is_type<g::number_lit>()) {
            e->kind = ast::ExprKind::number;
            e->spelling = n.string();
            const auto sv = n.string_view();
            const auto [ptr, ec] = std::from_chars(sv.data(), sv.data() + sv.size(), e->number_value);
            if (ec != std::errc() || !std::isfinite(e->number_value))
                diags_.error("E0102", e->range, fmt::format("number literal `{}` is out of range", sv));
        } else if (n.is_type<g::kw_true>() || n.is_type<g::kw_false>()) {
            e->kind = ast::ExprKind::boolean;
            e->bool_value = n.is_type<g::kw_true>();
        } else if (n.is_type<g::kw_none>()) {
            e->kind = ast::ExprKind::none;
        } else {
            e->kind = ast::ExprKind::string;
            e->parts = string_parts(n);
        }
        return e;
    }

    // ------------------------------------------------ expressions

    ast::ExprPtr make(ast::ExprKind kind, Range r) {
        auto e = std::make_unique<ast::Expr>();
        e->id = next_.exprs++;
        e->kind = kind;
        e->range = r;
        return e;
    }

    ast::ExprPtr binary(std::string op, ast::ExprPtr a, ast::ExprPtr b) {
        auto e = make(ast::ExprKind::binary, {file_, a->range.begin, b->range.end});
        e->op = std::move(op);
        e->operands.push_back(std::move(a));
        e->operands.push_back(std::move(b));
        return e;
    }

    // A left-associative chain: operand (op operand)*, with ops given by token nodes or fixed.
    ast::ExprPtr chain(const Node& n, const char* fixed_op) {
        ast::ExprPtr acc = expr(at(n, 0));
        for (std::size_t i = 1; i < n.children.size();) {
            std::string op = fixed_op ? std::string(fixed_op) : at(n, i++).string();
            acc = measured(binary(std::move(op), std::move(acc), expr(at(n, i++))));
        }
        return acc;
    }

    ast::Arg arg(const Node& n) {
        ast::Arg a;
        if (const Node* label = find<g::arg_label>(n)) a.label = name(at(*label, 0));
        a.value = expr(*n.children.back());
        return a;
    }

    ast::Pattern pattern(const Node& n) {
        ast::Pattern p;
        p.id = next_.patterns++;
        p.range = range(n);
        const Node& c = at(n, 0);
        if (c.is_type<g::pattern_path>()) {
            for (const auto& part : c.children) p.path.push_back(name(*part));
            p.kind = (p.path.size() == 1 && p.path[0].text == "_") ? ast::PatternKind::wildcard : ast::PatternKind::path;
        } else if (c.is_type<g::kw_none>()) {
            p.kind = ast::PatternKind::none;
        } else if (c.is_type<g::pattern_neg>()) {
            p.kind = ast::PatternKind::literal;
            auto neg = make(ast::ExprKind::unary, range(c));
            neg->op = "-";
            neg->operands.push_back(literal(at(c, 1)));
            p.literal = std::move(neg);
        } else {
            p.kind = ast::PatternKind::literal;
            p.literal = literal(c);
        }
        return p;
    }

    ast::ExprPtr postfix(const Node& n) {
        ast::ExprPtr acc = expr(at(n, 0));
        for (std::size_t i = 1; i < n.children.size(); ++i) {
            const Node& s = at(n, i);
            const Range r{file_, acc->range.begin, static_cast<std::uint32_t>(s.m_end.byte)};
            if (s.is_type<g::field_suffix>()) {
                auto e = make(ast::ExprKind::field, r);
                e->name = name(at(s, 0));
                e->operands.push_back(std::move(acc));
                acc = measured(std::move(e));
            } else if (s.is_type<g::index_suffix>()) {
                auto e = make(ast::ExprKind::index, r);
                e->operands.push_back(std::move(acc));
                e->operands.push_back(expr(at(s, 0)));
                acc = measured(std::move(e));
            } else if (const Node* red = find<g::reduce_args>(s)) {
                auto e = make(ast::ExprKind::reduce, r);
                e->name = name(at(*red, 0));
                e->operands.push_back(std::move(acc));
                e->operands.push_back(expr(at(*red, 1)));
                if (const Node* w = find<g::reduce_where>(*red)) e->where = expr(at(*w, 0));
                e->operands.push_back(expr(*red->children.back()));
                acc = measured(std::move(e));
            } else {  // call
                auto e = make(ast::ExprKind::call, r);
                e->operands.push_back(std::move(acc));
                for (const auto& a : s.children) e->args.push_back(arg(*a));
                acc = measured(std::move(e));
            }
        }
        return acc;
    }

    // The height of a finished node, from its children; a tree taller than the limit is cut off
    // with one error, so that no later pass can overflow the stack on it.
    ast::ExprPtr measured(ast::ExprPtr e) {
        std::uint32_t h = 0;
        auto see = [&](const ast::ExprPtr& c) {
            if (c) h = std::max(h, c->height);
        };
        for (const auto& c : e->operands) see(c);
        for (const auto& a : e->args) see(a.value);
        for (const auto& a : e->arms) {
            see(a.value);
            for (const auto& p : a.patterns) see(p.literal);
        }
        for (const auto& p : e->parts) see(p.expr);
        see(e->where);
        e->height = h + 1;
        if (e->height > g::max_expression_height) {
            if (!too_tall_) {
                diags_.error("E0105", e->range,
                             fmt::format("this expression is too long: more than {} operations inside one another",
                                         g::max_expression_height),
                             "split it into several definitions");
                too_tall_ = true;
            }
            return make(ast::ExprKind::none, e->range);
        }
        return e;
    }

    bool too_tall_ = false;

    ast::ExprPtr expr(const Node& n) { return measured(expr_unmeasured(n)); }

    ast::ExprPtr expr_unmeasured(const Node& n) {
        if (n.is_type<g::expr>() || n.is_type<g::coalesce>() || n.is_type<g::or_expr>() ||
            n.is_type<g::and_expr>() || n.is_type<g::compare>() || n.is_type<g::sum>() || n.is_type<g::product>() ||
            n.is_type<g::postfix>()) {
            if (n.children.size() == 1) return expr(at(n, 0));
        }
        if (n.is_type<g::coalesce>()) return chain(n, "??");
        if (n.is_type<g::or_expr>()) return chain(n, "or");
        if (n.is_type<g::and_expr>()) return chain(n, "and");
        if (n.is_type<g::compare>() || n.is_type<g::sum>() || n.is_type<g::product>()) return chain(n, nullptr);
        if (n.is_type<g::postfix>()) return postfix(n);
        if (n.is_type<g::not_apply>() || n.is_type<g::neg_expr>()) {
            auto e = make(ast::ExprKind::unary, range(n));
            e->op = n.is_type<g::not_apply>() ? "not" : "-";
            e->operands.push_back(expr(at(n, 1)));
            return e;
        }
        if (n.is_type<g::if_expr>()) {
            auto e = make(ast::ExprKind::conditional, range(n));
            for (const auto& c : n.children) e->operands.push_back(expr(*c));
            return e;
        }
        if (n.is_type<g::let_expr>()) {
            auto e = make(ast::ExprKind::let, range(n));
            e->name = name(at(n, 0));
            e->operands.push_back(expr(at(n, 1)));
            e->operands.push_back(expr(at(n, 2)));
            return e;
        }
        if (n.is_type<g::iterate_expr>()) {   // children: the name, init, bound, body
            auto e = make(ast::ExprKind::iterate, range(n));
            e->name = name(at(n, 0));
            for (std::size_t i = 1; i < 4; ++i) e->operands.push_back(expr(at(n, i)));
            return e;
        }
        if (n.is_type<g::identifier>()) {
            auto e = make(ast::ExprKind::name, range(n));
            e->name = name(n);
            return e;
        }
        if (n.is_type<g::list_lit>()) {
            auto e = make(ast::ExprKind::list, range(n));
            for (const auto& c : n.children) e->operands.push_back(expr(*c));
            return e;
        }
        if (n.is_type<g::match_expr>()) {
            auto e = make(ast::ExprKind::match, range(n));
            e->operands.push_back(expr(at(n, 0)));
            for (std::size_t i = 1; i < n.children.size(); ++i) {
                const Node& a = at(n, i);
                ast::Arm arm;
                arm.range = range(a);
                for (std::size_t j = 0; j + 1 < a.children.size(); ++j) arm.patterns.push_back(pattern(at(a, j)));
                arm.value = expr(*a.children.back());
                e->arms.push_back(std::move(arm));
            }
            return e;
        }
        return literal(n);
    }

    // ------------------------------------------------ types

    ast::TypePtr type(const Node& n) {
        auto t = std::make_unique<ast::Type>();
        t->id = next_.types++;
        t->range = range(n);
        const Node& base = at(n, 0);
        t->optional = find<g::type_optional>(n) != nullptr;
        if (base.is_type<g::type_list>()) {
            t->kind = ast::TypeKind::list;
            t->element = type(at(base, 0));
        } else if (base.is_type<g::type_ranged>()) {
            t->kind = at(base, 0).is_type<g::kw_int>() ? ast::TypeKind::integer : ast::TypeKind::number;
            if (const Node* r = find<g::type_range>(base)) {
                t->lo = expr(at(*r, 0));
                t->hi = expr(at(*r, 1));
            }
        } else if (base.is_type<g::type_named>()) {
            t->kind = ast::TypeKind::named;
            t->name = name(base);
        } else {
            t->kind = base.is_type<g::kw_bool>()     ? ast::TypeKind::boolean
                      : base.is_type<g::kw_string>() ? ast::TypeKind::string
                      : base.is_type<g::kw_dist>()   ? ast::TypeKind::dist
                      : base.is_type<g::kw_bin>()    ? ast::TypeKind::bin
                                                     : ast::TypeKind::behaviour;
        }
        return t;
    }

    // ------------------------------------------------ statements

    std::vector<ast::StmtPtr> block(const Node& n) {
        std::vector<ast::StmtPtr> out;
        for (const auto& c : n.children) out.push_back(stmt(*c));
        return out;
    }

    ast::StmtPtr stmt(const Node& n) {
        auto s = std::make_unique<ast::Stmt>();
        s->range = range(n);
        if (n.is_type<g::let_stmt>()) {
            s->kind = ast::StmtKind::let;
            s->name = name(at(n, 0));
            if (const Node* t = find<g::type>(n)) s->type = type(*t);
            s->value = expr(*n.children.back());
        } else if (n.is_type<g::assign_stmt>()) {
            s->kind = ast::StmtKind::assign;
            for (const auto& part : at(n, 0).children) {
                if (part->is_type<g::place_index>()) {
                    s->place.push_back({std::string(), range(*part)});
                    s->place_index.resize(s->place.size());
                    s->place_index.back() = expr(at(*part, 0));
                } else {
                    s->place.push_back(name(*part));
                }
            }
            s->place_index.resize(s->place.size());
            s->op = at(n, 1).string();
            s->value = expr(at(n, 2));
        } else if (n.is_type<g::if_stmt>()) {
            s->kind = ast::StmtKind::if_;
            s->branches.push_back({expr(at(n, 0)), block(at(n, 1)), {file_, range(n).begin, range(at(n, 1)).end}});
            for (std::size_t i = 2; i < n.children.size(); ++i) {
                const Node& e = at(at(n, i), 0);
                if (e.is_type<g::else_if>())
                    s->branches.push_back({expr(at(e, 0)), block(at(e, 1)), range(at(n, i))});
                else
                    s->branches.push_back({nullptr, block(e), range(at(n, i))});
            }
        } else if (n.is_type<g::for_stmt>()) {
            s->kind = ast::StmtKind::for_;
            s->name = name(at(n, 0));
            s->value = expr(at(n, 1));
            s->body = block(at(n, 2));
        } else if (n.is_type<g::propose_stmt>()) {
            s->kind = ast::StmtKind::propose;
            s->value = expr(at(n, 0));
        } else if (n.is_type<g::end_stmt>()) {
            s->kind = ast::StmtKind::end;
            s->value = expr(at(n, 0));
        } else {
            s->kind = ast::StmtKind::expr;
            s->value = expr(at(n, 0));
        }
        return s;
    }

    // ------------------------------------------------ declarations

    std::vector<ast::Property> properties(const Node& n, std::size_t from) {
        std::vector<ast::Property> out;
        for (std::size_t i = from; i < n.children.size(); ++i) {
            const Node& p = at(n, i);
            if (!p.is_type<g::property>()) continue;
            out.push_back({name(at(p, 0)), expr(at(p, 1)), range(p)});
        }
        return out;
    }

    ast::Var var(const Node& n) { return {name(at(n, 0)), type(at(n, 1)), expr(at(n, 2)), range(n)}; }

    ast::Agent agent(const Node& n) {
        ast::Agent a;
        a.range = range(n);
        a.sink = n.is_type<g::sink_decl>();
        a.name = name(at(n, 0));
        a.id = string_text(at(n, 1));
        a.id_range = range(at(n, 1));
        for (std::size_t i = 2; i < n.children.size(); ++i) {
            const Node& c = at(n, i);
            if (c.is_type<g::receives>()) a.receives = type(at(c, 0));
            else if (c.is_type<g::var_decl>()) a.vars.push_back(var(c));
            else if (c.is_type<g::handler>()) a.handlers.push_back({name(at(c, 0)), block(at(c, 1)), range(c)});
        }
        return a;
    }

    ast::CatalogueItem catalogue_item(const Node& n) {
        ast::CatalogueItem item;
        item.range = range(n);
        const Node& id = at(n, 0);
        item.id_range = range(id);
        const auto sv = id.string_view();
        const auto [ptr, ec] = std::from_chars(sv.data(), sv.data() + sv.size(), item.id);
        if (ec != std::errc() || ptr != sv.data() + sv.size())
            diags_.error("E0102", item.id_range, fmt::format("entry id `{}` does not fit in 64 bits", sv));
        if (const Node* doc = find<g::doc_string>(n)) item.doc = string_text(*doc);
        const Node& pattern = *find<g::entry_pattern>(n);
        item.pattern_range = range(pattern);
        for (const auto& c : pattern.children) {
            if (c->is_type<g::pattern_text>()) {
                item.pattern += c->string_view();
            } else {  // str_escape
                const char e = c->string_view()[1];
                item.pattern += e == 'n' ? '\n' : e == 't' ? '\t' : e;
            }
        }
        return item;
    }

    ast::Decl decl(const Node& n) {
        ast::Decl d;
        d.range = range(n);
        auto name_and_type = [&] {
            d.name = name(at(n, 0));
            if (const Node* t = find<g::type_annotation>(n)) d.type = type(at(*t, 0));
            d.value = expr(*n.children.back());
        };
        if (n.is_type<g::import_decl>()) {
            d.kind = ast::DeclKind::import;
            const Node& target = at(n, 0);
            if (target.is_type<g::dotted>()) {
                for (const auto& part : target.children) d.import_std.push_back(name(*part));
                d.name = d.import_std.back();
            } else {
                d.import_path = string_text(target);
                d.name = {d.import_path, range(target)};
            }
            if (const Node* alias = find<g::import_alias>(n)) d.alias = name(at(*alias, 0));
        } else if (n.is_type<g::enum_decl>()) {
            d.kind = ast::DeclKind::enum_;
            d.name = name(at(n, 0));
            for (std::size_t i = 1; i < n.children.size(); ++i) {
                const Node& m = at(n, i);
                ast::EnumMember member{name(at(m, 0)), std::nullopt, std::nullopt, range(m)};
                if (const Node* code = find<g::member_code>(m)) member.code = literal(at(*code, 0))->int_value;
                if (const Node* label = find<g::doc_string>(m)) member.label = string_text(*label);
                d.members.push_back(std::move(member));
            }
        } else if (n.is_type<g::record_decl>() || n.is_type<g::traits_decl>()) {
            d.kind = n.is_type<g::record_decl>() ? ast::DeclKind::record : ast::DeclKind::traits;
            std::size_t first = 0;
            if (d.kind == ast::DeclKind::record) {
                d.name = name(at(n, 0));
                first = 1;
            } else {
                d.name = {"traits", {file_, d.range.begin, d.range.begin + 6}};
            }
            for (std::size_t i = first; i < n.children.size(); ++i) {
                const Node& f = at(n, i);
                d.fields.push_back({name(at(f, 0)), type(at(f, 1)), range(f)});
                if (f.children.size() > 2 && at(f, 2).is_type<g::type_range>()) {   // `Control in [0, 2]`: E0700 in the checker
                    ast::Type& t = *d.fields.back().type;
                    if (t.lo) {
                        diags_.error("E0701", range(at(f, 2)), fmt::format("trait `{}` has a second range", d.fields.back().name.text),
                                     "a trait has one range, written once after its type");
                    } else {
                        t.lo = expr(at(at(f, 2), 0));
                        t.hi = expr(at(at(f, 2), 1));
                        t.range.end = range(at(f, 2)).end;   // the type with its range, as `number in [0, 10]`
                    }
                }
                const Node* doc = find<g::doc_string>(f);
                d.field_docs.push_back(doc ? string_text(*doc) : std::string());
            }
        } else if (n.is_type<g::input_decl>()) {
            d.kind = ast::DeclKind::input;
            d.name = name(at(n, 0));
            d.type = type(at(n, 1));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
        } else if (n.is_type<g::const_decl>()) {
            d.kind = ast::DeclKind::const_;
            name_and_type();
        } else if (n.is_type<g::def_decl>()) {
            d.kind = ast::DeclKind::def;
            name_and_type();
        } else if (n.is_type<g::fn_decl>()) {
            d.kind = ast::DeclKind::fn;
            d.name = name(at(n, 0));
            for (const auto& c : n.children) {
                if (c->is_type<g::fn_param>()) d.fields.push_back({name(at(*c, 0)), type(at(*c, 1)), range(*c)});
                if (c->is_type<g::fn_return>()) d.type = type(at(*c, 0));
            }
            d.value = expr(*n.children.back());
        } else if (n.is_type<g::behaviour_decl>()) {
            d.kind = ast::DeclKind::behaviour;
            d.name = name(at(n, 0));
            d.short_code = string_text(at(n, 1));
            d.short_code_range = range(at(n, 1));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
        } else if (n.is_type<g::value_decl>() || n.is_type<g::explanations_decl>() || n.is_type<g::governor_decl>()) {
            d.kind = n.is_type<g::value_decl>()          ? ast::DeclKind::value
                     : n.is_type<g::explanations_decl>() ? ast::DeclKind::explanations
                                                         : ast::DeclKind::governor;
            d.name = name(at(n, 0));
            if (const Node* f = find<g::explanations_for>(n)) d.names.push_back(name(at(*f, 0)));
            if (const Node* f = find<g::value_for>(n)) {
                d.each = name(at(*f, 0));
                d.each_list = expr(at(*f, 1));
            }
            d.properties = properties(n, 1);
        } else if (n.is_type<g::character_decl>()) {
            d.kind = ast::DeclKind::character;
            d.name = name(at(n, 0));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
            d.properties = properties(n, 1);
        } else if (n.is_type<g::rule_decl>()) {
            d.kind = ast::DeclKind::rule;
            const auto id = at(n, 0).string_view();
            const auto [ptr, ec] = std::from_chars(id.data(), id.data() + id.size(), d.rule_id);
            if (ec != std::errc() || ptr != id.data() + id.size())
                diags_.error("E0102", range(at(n, 0)), fmt::format("rule id `{}` does not fit in 64 bits", id));
            d.name = name(at(n, 0));
            d.doc = string_text(at(n, 1));
            if (const Node* when = find<g::rule_when>(n)) d.value = expr(at(*when, 0));
            const Node& effect = *find<g::rule_effect>(n);
            d.rule_mode = at(effect, 0).is_type<g::kw_require>() ? ast::RuleMode::require : ast::RuleMode::forbid;
            for (std::size_t i = 1; i < effect.children.size(); ++i) d.names.push_back(name(at(effect, i)));
        } else if (n.is_type<g::knowledge_decl>()) {
            d.kind = ast::DeclKind::knowledge;
            d.name = name(at(n, 0));
            d.properties = properties(n, 1);
            for (const auto& c : n.children) {
                if (!c->is_type<g::feature_decl>()) continue;
                ast::Feature f;
                f.range = range(*c);
                f.name = name(at(*c, 0));
                f.kind = name(at(*c, 1));
                if (const Node* t = find<g::feature_transform>(*c)) {
                    f.transform = name(at(*t, 0));
                    for (std::size_t i = 1; i < t->children.size(); ++i) f.transform_args.push_back(arg(at(*t, i)));
                }
                if (const Node* col = find<g::feature_column>(*c)) f.column = ast::Name{string_text(*col), range(*col)};
                f.query = expr(*c->children.back());
                d.features.push_back(std::move(f));
            }
        } else if (n.is_type<g::world_decl>()) {
            d.kind = ast::DeclKind::world;
            d.name = name(at(n, 0));
            for (std::size_t i = 1; i < n.children.size(); ++i) {
                const Node& c = at(n, i);
                if (c.is_type<g::param_decl>()) {
                    ast::Var p = var(c);
                    d.params.push_back({std::move(p.name), std::move(p.type), p.range});
                    d.param_defaults.push_back(std::move(p.init));
                } else if (c.is_type<g::steps_item>()) {
                    d.steps = expr(at(c, 0));
                } else {
                    d.agents.push_back(agent(c));
                }
            }
        } else if (n.is_type<g::catalogue_decl>()) {
            d.kind = ast::DeclKind::catalogue;
            d.name = name(at(n, 0));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
            for (const auto& c : n.children)
                if (c->is_type<g::catalogue_entry>()) d.entries.push_back(catalogue_item(*c));
        } else if (n.is_type<g::table_decl>()) {
            d.kind = ast::DeclKind::table;
            d.name = name(at(n, 0));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
            d.properties = properties(n, 1);
        } else if (n.is_type<g::allow_decl>()) {
            d.kind = ast::DeclKind::allow;
            d.name = name(at(n, 0));
            d.subject_kind = name(at(n, 1));
            const Node& target = at(n, 2);
            d.subject = {target.string(), range(target)};
            if (target.is_type<g::integer_lit>()) {
                d.subject_id = literal(target)->int_value;
            } else {
                d.subject = name(target);
            }
            if (const Node* reason = find<g::allow_reason>(n)) d.reason = string_text(*reason);
        } else {  // scenario
            d.kind = ast::DeclKind::scenario;
            d.name = name(at(n, 0));
            if (const Node* doc = find<g::doc_string>(n)) d.doc = string_text(*doc);
            for (std::size_t i = 1; i < n.children.size(); ++i) {
                const Node& c = at(n, i);
                if (c.is_type<g::doc_string>()) continue;
                ast::ScenarioItem item;
                item.range = range(c);
                if (c.is_type<g::scen_world>()) {
                    item.kind = ast::ScenarioItemKind::world;
                    item.name = name(at(c, 0));
                } else if (c.is_type<g::scen_policy>()) {
                    item.kind = ast::ScenarioItemKind::policy;
                    item.text = string_text(at(c, 0));
                    item.name = {item.text, range(at(c, 0))};
                } else if (c.is_type<g::scen_character>()) {
                    item.kind = ast::ScenarioItemKind::character;
                    item.name = name(at(c, 0));
                } else if (c.is_type<g::scen_set>()) {
                    item.kind = ast::ScenarioItemKind::set;
                    item.name = name(at(c, 0));
                    item.value = expr(at(c, 1));
                } else if (c.is_type<g::scen_steps>()) {
                    item.kind = ast::ScenarioItemKind::steps;
                    item.value = expr(at(c, 0));
                } else if (c.is_type<g::scen_seed>()) {
                    item.kind = ast::ScenarioItemKind::seed;
                    item.value = expr(at(c, 0));
                } else {
                    item.kind = ast::ScenarioItemKind::expect;
                    item.value = expr(at(c, 0));
                }
                d.items.push_back(std::move(item));
            }
        }
        return d;
    }
};

// A syntax error as PEGTL reports it, made more helpful where the text at the error shows what
// the author most likely meant.
struct SyntaxError {
    std::string message;
    std::string help;
    std::uint32_t at;
};

SyntaxError refine(std::string message, std::string_view text, std::uint32_t at) {
    SyntaxError e{std::move(message), {}, at};
    const char c = at < text.size() ? text[at] : '\0';
    const char next = at + 1 < text.size() ? text[at + 1] : '\0';
    auto starts = [&](std::string_view word) {
        if (text.substr(at, word.size()) != word) return false;
        const std::size_t after = at + word.size();
        return after >= text.size() || !(std::isalnum(static_cast<unsigned char>(text[after])) || text[after] == '_');
    };
    if (e.message.starts_with("expected `;`") || e.message.starts_with("expected `{`") ||
        e.message.starts_with("expected `then`")) {
        if (c == '=' && next != '=' && next != '>') {
            e.help = "to compare two values, write `==`";
        } else if (e.message.starts_with("expected `;`") && (c == '<' || c == '>' || ((c == '=' || c == '!') && next == '='))) {
            e.help = "comparisons do not chain: write `a < b and b < c`";
        }
    }
    if (e.message.starts_with("expected `;`") && e.help.empty()) {
        // A missing `;` is best shown right after the last token, not at the start of the next line.
        std::uint32_t back = at;
        while (back > 0 && std::isspace(static_cast<unsigned char>(text[back - 1]))) --back;
        if (text.substr(back, at - back).find('\n') != std::string_view::npos) e.at = back;
    }
    if (e.message == "expected a name") {
        for (const char* word : {"and", "else", "false", "for", "if", "in", "iterate", "let", "match", "none", "not", "or", "propose",
                                 "then", "true"})
            if (starts(word)) {
                e.message = fmt::format("`{}` is a reserved word and cannot be a name", word);
                break;
            }
    }
    if (e.message.starts_with("expected `\"` to end the string")) {
        if (c == '}') {
            e.message = "a `}` inside a string must be written `\\}`";
        } else {
            e.message = "this string is not closed before the end of the line";
            e.help = "strings end on the line they start; write `\\n` for a line break";
        }
    }
    return e;
}

}  // namespace

bool validate_encoding(const SourceSet& sources, std::uint32_t file, Diagnostics& diags) {
    const std::string_view text = sources.file(file).text();
    if (text.size() > max_file_bytes) {
        diags.file_error("E0001", sources.file(file).path(),
                         fmt::format("file is {} bytes; the limit is {} bytes (4 MiB)", text.size(), max_file_bytes));
        return false;
    }
    if (const auto bad = check_utf8(text)) {
        const Range r{file, static_cast<std::uint32_t>(bad->at), static_cast<std::uint32_t>(bad->at + 1)};
        diags.error("E0002", r, fmt::format("{}; policy files are UTF-8 text", bad->what == "a NUL byte" ? "file contains a NUL byte" : bad->what));
        return false;
    }
    return true;
}

std::optional<ast::Module> parse_module(const SourceSet& sources, std::uint32_t file, Diagnostics& diags) {
    ast::NodeCounts ids;
    return parse_module(sources, file, diags, ids);
}

std::optional<ast::Module> parse_module(const SourceSet& sources, std::uint32_t file, Diagnostics& diags, ast::NodeCounts& ids) {
    if (!validate_encoding(sources, file, diags)) return std::nullopt;
    const SourceFile& src = sources.file(file);
    pegtl::memory_input in(src.text().data(), src.text().size(), src.path());
    CommentLog comments;
    std::unique_ptr<Node> root;
    try {
        root = pegtl::parse_tree::parse<g::file, selector, comment_action, g::control>(in, comments);
    } catch (const pegtl::parse_error& e) {
        const auto& pos = e.positions().front();
        const std::string message(e.message());
        const bool depth = message.find("nesting") != std::string::npos;
        SyntaxError s = refine(message, src.text(), static_cast<std::uint32_t>(pos.byte));
        if (depth) s.help = "split the expression into smaller definitions";
        diags.error(depth ? "E0101" : "E0100", Range{file, s.at, s.at + (s.at < src.text().size() ? 1u : 0u)}, s.message,
                    s.help);
        return std::nullopt;
    }
    if (!root) {
        diags.error("E0100", Range{file, 0, 0}, "expected a declaration");
        return std::nullopt;
    }
    const std::size_t before = diags.error_count();
    Builder builder(file, diags, ids);
    ast::Module m = builder.module(*root);
    for (const auto& [begin, end] : comments.spans) m.comments.push_back({Range{file, begin, end}});
    if (diags.error_count() != before) return std::nullopt;
    return m;
}

std::size_t analyze_grammar() { return pegtl::analyze<g::file>(-1); }

}  // namespace ethos
