// `allow L001 rule 2 "why";`: a lint finding a facility has reviewed and accepts. The code must be
// one of lint's (engine/shape/lint_codes.hpp), the subject what that code's findings are placed on and declared
// where the allow can see it, and each finding allowed once. `ethos lint` applies them.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "engine/checker/checker_impl.hpp"

namespace ethos::check {

using shape::lint_codes;
using shape::lint_subject;
using shape::LintCode;
using shape::LintSubject;
using shape::subject_word;

namespace {

std::optional<SymbolKind> symbol_kind(LintSubject s) {
    switch (s) {
        case LintSubject::rule: return SymbolKind::rule;
        case LintSubject::behaviour: return SymbolKind::behaviour;
        case LintSubject::knowledge: return SymbolKind::knowledge;
        case LintSubject::character: return SymbolKind::character;
        case LintSubject::allow: return std::nullopt;
    }
    return std::nullopt;
}

std::string example(std::string_view code, LintSubject s) {
    return fmt::format("write `allow {} {} {} \"…\";`", code, subject_word(s), s == LintSubject::rule ? "ID" : "NAME");
}

}  // namespace

void Checker::check_allows() {
    std::vector<std::string> codes;
    for (const LintCode& c : lint_codes) codes.emplace_back(c.code);
    // (code, subject) → the first allow of it
    std::map<std::tuple<std::string, LintSubject, std::string>, Range> seen;
    for (std::uint32_t m = 0; m < p_.program.modules.size(); ++m) {
        for (const ast::Decl& d : p_.program.modules[m].ast.decls) {
            if (d.kind != ast::DeclKind::allow) continue;
            const std::string& code = d.name.text;
            const std::optional<LintSubject> subject = lint_subject(code);
            if (!subject) {
                diags_.error("E0480", d.name.range, fmt::format("`{}` is not the code of a lint finding", code),
                             did_you_mean(code, codes).empty() ? fmt::format("the codes are {}", fmt::join(codes, ", "))
                                                               : did_you_mean(code, codes));
                continue;
            }
            if (*subject == LintSubject::allow) {
                diags_.error("E0481", d.subject_kind.range, fmt::format("{} is about an `allow` itself; a policy cannot allow it", code),
                             fmt::format("accept it on the command line: `ethos lint --allow {}`", code));
                continue;
            }
            if (d.subject_kind.text != subject_word(*subject)) {
                diags_.error("E0481", d.subject_kind.range,
                             fmt::format("{} is about {}, not `{}`", code, with_article(*symbol_kind(*subject)), d.subject_kind.text),
                             example(code, *subject));
                continue;
            }
            // What the subject is called among the module's visible symbols.
            const SymbolKind kind = *symbol_kind(*subject);
            std::string name = d.subject.text;
            if (kind == SymbolKind::rule) {
                if (!d.subject_id) {
                    diags_.error("E0482", d.subject.range, fmt::format("a rule is named by its id, not `{}`", d.subject.text),
                                 example(code, *subject));
                    continue;
                }
                name = std::to_string(*d.subject_id);
            }
            bool found = false;
            for (std::uint32_t i : lookup_all(m, kind == SymbolKind::rule ? "rule " + name : name)) found |= sym(i).kind == kind;
            if (!found) {
                std::vector<std::string> names;
                std::vector<std::int64_t> ids;
                for (const auto& entry : visible_[m])
                    for (std::uint32_t i : entry.second)
                        if (sym(i).kind == kind) {
                            names.push_back(entry.first);
                            if (kind == SymbolKind::rule) ids.push_back(sym(i).decl->rule_id);
                        }
                const std::string what = kind == SymbolKind::rule ? fmt::format("rule {}", name) : fmt::format("{} `{}`", subject_word(*subject), name);
                // Rule ids are not spelt: a near id is no likelier than any other, so all are listed.
                std::string help = names.empty() ? fmt::format("it has no {}", subject_word(*subject)) : did_you_mean(name, names);
                if (kind == SymbolKind::rule && !ids.empty()) {
                    std::sort(ids.begin(), ids.end());
                    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
                    help = fmt::format("its rules are {}", fmt::join(ids, ", "));
                }
                diags_.error("E0482", d.subject.range, fmt::format("the program declares no {}", what), help);
                continue;
            }
            const auto [it, fresh] = seen.try_emplace({code, *subject, name}, d.range);
            if (!fresh) {
                auto& e = diags_.error("E0483", d.range, fmt::format("{} of {} {} is allowed twice", code, subject_word(*subject), name),
                                       "keep one, with the reason");
                e.notes.push_back({it->second, "first allowed here"});
                continue;
            }
            p_.allows.push_back({code, *subject, name, d.reason, d.range});
        }
    }
}

}  // namespace ethos::check
