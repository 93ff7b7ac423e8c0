// The expression checker, declared once for its parts: expressions.cpp, expression_names.cpp, expression_calls.cpp.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "engine/builtins/registry.hpp"
#include "engine/checker/checker_impl.hpp"
#include "engine/reductions/registry.hpp"

namespace ethos::check {

// Helpers that more than one part of the expression checker uses.
inline bool one_of(const std::string& s, std::initializer_list<const char*> xs) {
    return std::any_of(xs.begin(), xs.end(), [&](const char* x) { return s == x; });
}

class ExprChecker {
public:
    ExprChecker(Checker& c, Context& cx) : c_(c), cx_(cx), t_(c.types()) {}

    TypeId run(const ast::Expr& e) {
        const TypeId t = narrowed_type(e, check(e));
        c_.out().set_type(e, t);
        return t;
    }

private:
    Checker& c_;
    Context& cx_;
    TypeTable& t_;

    TypeId sub(const ast::Expr& e) { return c_.expr(e, cx_); }

    void bind(const ast::Expr& e, Binding::Kind kind, std::uint32_t a = 0, std::uint32_t b = 0) {
        c_.out().bind(e, Binding{kind, a, b});
    }

    Diagnostic& error(const char* code, Range r, std::string msg, std::string help = {}) {
        return c_.diags().error(code, r, std::move(msg), std::move(help));
    }

    std::string name_of(TypeId t) const { return c_.type_name(t); }
    bool bad(TypeId t) const { return t_.kind(t) == TypeKind::error; }

    TypeId want(const ast::Expr& e, TypeId type, const char* what) { return c_.expect_type(e, cx_, type, what); }

    TypeId numeric(const ast::Expr& e, const char* what) { return operand_numeric(e, sub(e), what, false); }

    // ------------------------------------------------ entry, operators, if, let, match, reductions (expressions.cpp)
    TypeId operand_numeric(const ast::Expr& e, TypeId t, const char* what, bool threshold_ok);
    std::string optional_help(const ast::Expr& e);
    TypeId unary(const ast::Expr& e);
    bool comparable(TypeId a, TypeId b) const;
    TypeId binary(const ast::Expr& e);
    TypeId join_or_report(TypeId a, TypeId b, Range r, const char* what);
    TypeId conditional(const ast::Expr& e);
    TypeId let(const ast::Expr& e);
    TypeId iterate(const ast::Expr& e);
    TypeId match(const ast::Expr& e);
    void pattern_path(const ast::Pattern& p, TypeId base, std::set<std::string>& covered);
    TypeId reduce(const ast::Expr& e);
    TypeId string(const ast::Expr& e);
    TypeId check(const ast::Expr& e);

    // ------------------------------------------------ narrowing by none tests (narrowing.cpp)
    std::optional<Narrowed> stable_path(const ast::Expr& e);
    std::vector<Narrowed> narrowed_when(const ast::Expr& condition, bool holds);
    const Narrowed* narrowing_of(const ast::Expr& e);
    TypeId narrowed_type(const ast::Expr& e, TypeId type);
    // The none tests `facts` hold while it lives (the right operand of `and`, a branch of `if`).
    class Narrowing {
    public:
        Narrowing(ExprChecker& x, std::vector<Narrowed> facts) : stack_(x.c_.narrowed()), base_(stack_.size()) {
            for (Narrowed& n : facts) stack_.push_back(std::move(n));
        }
        ~Narrowing() { stack_.resize(base_); }
        Narrowing(const Narrowing&) = delete;
        Narrowing& operator=(const Narrowing&) = delete;

    private:
        std::vector<Narrowed>& stack_;
        std::size_t base_;
    };

    // ------------------------------------------------ names, fields, indexing, lists (expression_names.cpp)
    TypeId name(const ast::Expr& e);
    std::string unknown_name_help(const std::string& n);
    std::optional<TypeId> world_name(const std::string& n, const ast::Expr* use = nullptr);
    TypeId field(const ast::Expr& e);
    TypeId enum_member(Symbol& s, const ast::Expr& e);
    TypeId trait(Symbol& s, const ast::Expr& e);
    TypeId alias_member(Symbol& s, const ast::Expr& e);
    std::uint32_t alias_module(const Symbol& s) const;
    TypeId index(const ast::Expr& e);
    TypeId list(const ast::Expr& e);
    TypeId parse_call(const builtins::Builtin& b, const ast::Expr& e);

    // ------------------------------------------------ calls (expression_calls.cpp)
    bool positional(const ast::Expr& e, std::size_t n, const std::string& fname);
    std::vector<const ast::Expr*> named(const ast::Expr& e, const std::string& fname, const std::vector<std::string>& params,
                                        std::size_t required, const char* noun = "parameter");
    TypeId call(const ast::Expr& e);
    TypeId user_call(std::uint32_t index, const ast::Expr& e);
    TypeId construct(Symbol& s, const ast::Expr& e);
    TypeId builtin(const std::string& f, const ast::Expr& e);
    TypeId numbers(const builtins::Builtin& b, const ast::Expr& e);
    TypeId own_rule(const builtins::Builtin& b, const ast::Expr& e);
    TypeId rounding_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId enum_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId list_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId sequence_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId list_with(TypeId list, TypeId element, Range r, const char* what);
    TypeId random_call(const builtins::Builtin& b, const ast::Expr& e);
    void where_drawn(const builtins::Builtin& b, const ast::Expr& e);
    static std::vector<std::string> param_names(const builtins::Builtin& b);
    TypeId distribution_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId discretise_call(const builtins::Builtin& b, const ast::Expr& e);
    TypeId scenario_builtin(const std::string& f, const ast::Expr& e);
    TypeId behaviour_id(const ast::Expr& e);
    TypeId decide(const ast::Expr& e);
    TypeId last_verdict(const ast::Expr& e);   // E0740, E0741
};

}  // namespace ethos::check
