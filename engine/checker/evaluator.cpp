// A governor's evaluator: which function it is, and that its assessment and verdict records have
// fields the governor can fill and read (engine/shape/evaluator.hpp). Without `evaluator:`, a governor
// uses std.psrb's `psrb`, the paper's Algorithm 1.
#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "engine/checker/checker_impl.hpp"

namespace ethos::check {

namespace {

struct Expected {
    const char* name;
    const char* type;   // as the checker prints it, or "a record" / "an enum"
};

constexpr Expected assessment_fields[] = {{"rules", "list<int>"},        {"opinion", "int"},
                                          {"intention", "list<string>"}, {"values", "a list of records"},
                                          {"risk", "number"},            {"risk_threshold", "threshold"},
                                          {"neighbours", "a list of records"}};
constexpr Expected valuation_fields[] = {{"name", "string"},         {"utility", "number"}, {"positive", "threshold"},
                                         {"negative", "threshold"}, {"each", "a list of records"}};
// A per-person value's utility of one element of its list: who it is, and the utility.
constexpr Expected person_fields[] = {{"who", "string"}, {"utility", "number"}};
constexpr Expected neighbour_fields[] = {{"id", "int"}, {"label", "int"}, {"intention", "list<string>"}, {"distance", "number"}, {"weight", "number"}};
// The known fields' kinds, by their index in assessment_fields.
constexpr AssessmentField known_fields[] = {AssessmentField::rules, AssessmentField::opinion, AssessmentField::intention,
                                            AssessmentField::values, AssessmentField::risk, AssessmentField::risk_threshold,
                                            AssessmentField::neighbours};

template <std::size_t N>
std::optional<std::uint32_t> index_of(const Expected (&table)[N], const std::string& name) {
    for (std::uint32_t i = 0; i < N; ++i)
        if (name == table[i].name) return i;
    return std::nullopt;
}

template <std::size_t N>
std::string names_of(const Expected (&table)[N]) {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) out += fmt::format("{}`{}`", i == 0 ? "" : i + 1 == N ? " and " : ", ", table[i].name);
    return out;
}

}  // namespace

std::optional<std::uint32_t> Checker::default_evaluator() const {
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        const Symbol& x = p_.symbols[i];
        const Module& m = p_.program.modules[x.module];
        if (x.kind == SymbolKind::function && x.name == "psrb" && m.stdlib && m.path.stem() == "psrb") return i;
    }
    return std::nullopt;
}

std::optional<std::uint32_t> Checker::evaluator_of(const ast::Decl& d, std::uint32_t module) {
    if (d.kind == ast::DeclKind::governor) {
        if (const ast::Property* named = property(d.properties, "evaluator"))
            return named_declaration(*named->value, module, SymbolKind::function, "function");
    } else if (!d.names.empty()) {
        for (std::uint32_t i : lookup_all(module, d.names[0].text))
            if (sym(i).kind == SymbolKind::function) {
                ++sym(i).uses;
                return i;
            }
        std::vector<std::string> names;
        for (const Symbol& x : p_.symbols)
            if (x.kind == SymbolKind::function && !lookup_all(module, x.name).empty()) names.push_back(x.name);
        diags_.error("E0363", d.names[0].range, fmt::format("unknown function `{}`", d.names[0].text), unknown_name_help(d.names[0].text, names));
        return std::nullopt;
    }
    return default_evaluator();
}

const std::vector<ast::Arg>* Checker::assess_arguments(const ast::Property& assess, const RecordInfo& assessment) {
    const ast::Expr& e = *assess.value;
    const bool call = e.kind == ast::ExprKind::call && !e.operands.empty() && e.operands[0]->kind == ast::ExprKind::name;
    if (!call || e.operands[0]->name.text != assessment.name) {
        diags_.error("E0530", e.range,
                     fmt::format("`assess` gives the evaluator's assessment record `{}` its fields, e.g. `{}(field: expression, …)`",
                                 assessment.name, assessment.name),
                     call ? fmt::format("the evaluator's assessment is `{}`, not `{}`", assessment.name, e.operands[0]->name.text)
                          : std::string("name the record and label each field"));
        return nullptr;
    }
    std::vector<std::string> fields;
    for (const auto& [name, type] : assessment.fields) fields.push_back(name);
    std::map<std::string, Range> seen;
    bool ok = true;
    for (const ast::Arg& a : e.args) {
        if (!a.label) {
            diags_.error("E0530", a.value->range, "each field `assess` gives is labelled with its name, e.g. `urgency: need * 2`");
            ok = false;
            continue;
        }
        const std::string& name = a.label->text;
        if (index_of(assessment_fields, name)) {
            diags_.error("E0532", a.label->range, fmt::format("the governor fills `{}` of `{}` itself", name, assessment.name),
                         "`assess` gives only the fields the governor does not know; remove this one");
            ok = false;
        } else if (std::find(fields.begin(), fields.end(), name) == fields.end()) {
            diags_.error("E0531", a.label->range, fmt::format("`{}` has no field `{}`", assessment.name, name),
                         [&] {
                             const std::string near = did_you_mean(name, fields);
                             return near.empty() ? fmt::format("add `{}` to the record `{}`, or remove it here", name, assessment.name) : near;
                         }());
            ok = false;
        } else if (auto [it, fresh] = seen.emplace(name, a.label->range); !fresh) {
            auto& d = diags_.error("E0533", a.label->range, fmt::format("`assess` gives the field `{}` twice", name));
            d.notes.push_back({it->second, "first given here"});
            ok = false;
        }
    }
    return ok ? &e.args : nullptr;
}

std::optional<EvaluatorInfo> Checker::evaluator_shape(std::uint32_t fn, Range where, const ast::Property* assess, bool lenient,
                                                      std::uint32_t module) {
    check_symbol(fn);
    const ast::Decl& fd = *sym(fn).decl;
    auto fail = [&](std::string message, std::string help = {}) {
        diags_.error("E0388", where, std::move(message), std::move(help));
        return std::nullopt;
    };
    const TypeId param = fd.fields.size() == 1 ? resolve_type(*fd.fields[0].type, sym(fn).module) : types_.error();
    const TypeId result = sym(fn).type;
    if (types_.kind(param) != TypeKind::record || types_.kind(result) != TypeKind::record)
        return fail(fmt::format("the evaluator `{}` must be a function from one assessment record to a verdict record", sym(fn).name));
    EvaluatorInfo info;
    info.function = fn;
    info.shape.assessment_record = types_.info(param).ref;
    const RecordInfo& assessment = p_.records[info.shape.assessment_record];
    auto wrong = [&](const RecordInfo& r, const std::string& field, const char* want, TypeId got) {
        return fail(fmt::format("field `{}` of `{}` must be {}, but is {}", field, r.name, want, type_name(got)));
    };
    auto unknown = [&](const RecordInfo& r, const std::string& field, const std::string& known, std::string help = {}) {
        return fail(fmt::format("the governor cannot fill field `{}` of `{}`; it knows {}", field, r.name, known), std::move(help));
    };
    // The fields the governor's `assess:` gives, checked against the record first.
    const std::vector<ast::Arg>* given = nullptr;
    if (assess) {
        given = assess_arguments(*assess, assessment);
        if (!given) return std::nullopt;
    }
    auto given_for = [&](const std::string& field) -> const ast::Arg* {
        if (given)
            for (const ast::Arg& a : *given)
                if (a.label->text == field) return &a;
        return nullptr;
    };
    for (const auto& [field, type] : assessment.fields) {
        const auto at = index_of(assessment_fields, field);
        if (!at) {
            const ast::Arg* a = given_for(field);
            if (!a && !lenient)
                return unknown(assessment, field, names_of(assessment_fields),
                               fmt::format("give it an expression in the governor: `assess: {}({}: …);`", assessment.name, field));
            // A `threshold` field is the character as the evaluator may see it: a number computed
            // from the traits, compared only as a threshold test.
            const bool threshold = types_.kind(type) == TypeKind::threshold;
            if (a) {
                Context cx;
                cx.where = Where::governor;
                cx.module = module;           // the governor's
                cx.candidate = true;
                cx.traits = true;             // refused below unless the field is a threshold
                const TypeId got = expect_type(*a->value, cx, threshold ? types_.number() : type,
                                               threshold ? "a threshold field" : "an assessed field");
                if (types_.kind(got) == TypeKind::error) return std::nullopt;
                // An enum-typed field may read enum traits: how an evaluator reads a character's level.
                const bool level = types_.kind(type) == TypeKind::enumeration && !cx.used_numeric_traits;
                if (cx.used_traits && !threshold && !level) {
                    diags_.error("E0620", a->value->range,
                                 fmt::format("the assessed field `{}` of `{}` reads the character's traits, but is {}", field,
                                             assessment.name, type_name(type)),
                                 fmt::format("the character reaches an evaluator only through thresholds: give it type threshold "
                                             "(`{}: threshold` in the record `{}`), and compare it with a number",
                                             field, assessment.name));
                    return std::nullopt;
                }
            }
            if (threshold) {
                info.shape.trait_thresholds.push_back(field);
                info.trait_thresholds.push_back(a ? a->value.get() : nullptr);
                info.shape.assessment.push_back(AssessmentField::trait_threshold);
                continue;
            }
            info.shape.assessed.push_back(field);
            info.assessed.push_back(a ? a->value.get() : nullptr);
            info.shape.assessment.push_back(AssessmentField::assessed);
            continue;
        }
        const auto which = known_fields[*at];
        const char* want = assessment_fields[*at].type;
        if (which == AssessmentField::values) {
            const TypeId element = types_.kind(type) == TypeKind::list ? types_.info(type).element : types_.error();
            if (types_.kind(element) != TypeKind::record) return wrong(assessment, field, want, type);
            info.shape.valuation_record = types_.info(element).ref;
            const RecordInfo& valuation = p_.records[*info.shape.valuation_record];
            for (const auto& [vfield, vtype] : valuation.fields) {
                const auto vat = index_of(valuation_fields, vfield);
                if (!vat) return unknown(valuation, vfield, names_of(valuation_fields));
                if (*vat == static_cast<std::uint32_t>(ValuationField::each)) {
                    // The per-person utilities: `list<P>` with P's fields among `who` and `utility`.
                    // Checked with the governor, once: not again for the outcomes of its explanations.
                    if (lenient) {
                        info.shape.valuation.push_back(ValuationField::each);
                        continue;
                    }
                    const TypeId person = types_.kind(vtype) == TypeKind::list ? types_.info(vtype).element : types_.error();
                    const std::string each_name = vfield;   // not the binding: clang 14 cannot capture one
                    auto refuse = [&](std::string message) {
                        diags_.error("E0726", where, std::move(message),
                                     fmt::format("declare `{}: list<person>` with `record person {{ who: string, utility: number }}` "
                                                 "(`utility: number?` when a person's utility may be none)",
                                                 each_name));
                        return std::nullopt;
                    };
                    if (types_.kind(person) != TypeKind::record)
                        return refuse(fmt::format("field `{}` of `{}` must be a list of records, but is {}", vfield, valuation.name,
                                                  type_name(vtype)));
                    info.shape.person_record = types_.info(person).ref;
                    const RecordInfo& pr = p_.records[*info.shape.person_record];
                    for (const auto& [pfield, ptype] : pr.fields) {
                        const auto pat = index_of(person_fields, pfield);
                        if (!pat)
                            return refuse(fmt::format("the governor cannot fill field `{}` of `{}`; it knows {}", pfield, pr.name,
                                                      names_of(person_fields)));
                        const bool utility = *pat == static_cast<std::uint32_t>(PersonField::utility);
                        const bool optional = utility && ptype == types_.optional(types_.number());
                        if (type_name(ptype) != person_fields[*pat].type && !optional)
                            return refuse(fmt::format("field `{}` of `{}` must be {}, but is {}", pfield, pr.name,
                                                      utility ? "number or number?" : person_fields[*pat].type, type_name(ptype)));
                        if (optional) info.shape.person_utility_optional = true;
                        info.shape.person.push_back(static_cast<PersonField>(*pat));
                    }
                    info.shape.valuation.push_back(ValuationField::each);
                    continue;
                }
                // A utility may be `number?`, which holds the `none` of an absent value (an
                // optional value's); a record of plain values may declare it too.
                const bool optional_utility = *vat == static_cast<std::uint32_t>(ValuationField::utility) &&
                                              vtype == types_.optional(types_.number());
                if (type_name(vtype) != valuation_fields[*vat].type && !optional_utility)
                    return wrong(valuation, vfield, *vat == static_cast<std::uint32_t>(ValuationField::utility) ? "number or number?"
                                                                                                            : valuation_fields[*vat].type,
                                 vtype);
                if (optional_utility) info.shape.utility_optional = true;
                info.shape.valuation.push_back(static_cast<ValuationField>(*vat));
            }
        } else if (which == AssessmentField::neighbours) {
            const TypeId element = types_.kind(type) == TypeKind::list ? types_.info(type).element : types_.error();
            if (types_.kind(element) != TypeKind::record) return wrong(assessment, field, want, type);
            info.shape.neighbour_record = types_.info(element).ref;
            const RecordInfo& neighbour = p_.records[*info.shape.neighbour_record];
            for (const auto& [nfield, ntype] : neighbour.fields) {
                const auto nat = index_of(neighbour_fields, nfield);
                if (!nat) return unknown(neighbour, nfield, names_of(neighbour_fields));
                if (type_name(ntype) != neighbour_fields[*nat].type) return wrong(neighbour, nfield, neighbour_fields[*nat].type, ntype);
                info.shape.neighbour.push_back(static_cast<NeighbourField>(*nat));
            }
        } else if (type_name(type) != want) {
            return wrong(assessment, field, want, type);
        }
        info.shape.assessment.push_back(which);
    }
    // What a decision can show of a verdict's other fields (docs/language.md, *Evaluator*).
    auto scalar = [&](TypeId t) {
        const TypeKind k = types_.kind(t);
        return k == TypeKind::integer || k == TypeKind::number || k == TypeKind::boolean || k == TypeKind::string ||
               k == TypeKind::enumeration || k == TypeKind::behaviour;
    };
    auto listed = [&](TypeId t) { return scalar(t) || (types_.kind(t) == TypeKind::list && scalar(types_.info(t).element)); };
    auto reportable = [&](TypeId t) { return listed(t) || (types_.kind(t) == TypeKind::optional && listed(types_.info(t).element)); };
    info.shape.verdict_record = types_.info(result).ref;
    const RecordInfo& verdict = p_.records[info.shape.verdict_record];
    std::optional<std::uint32_t> outcome, desirability;
    for (std::uint32_t i = 0; i < verdict.fields.size(); ++i) {
        const auto& [field, type] = verdict.fields[i];
        if (field == "outcome" || field == "branch") {
            if (types_.kind(type) != TypeKind::enumeration) return wrong(verdict, field, "an enum", type);
            (field == "outcome" ? outcome : info.shape.branch_field) = i;
            (field == "outcome" ? info.shape.outcome_enum : info.shape.branch_enum.emplace()) = types_.info(type).ref;
        } else if (field == "desirability") {
            if (type != types_.integer() && type != types_.number()) return wrong(verdict, field, "int or number", type);
            desirability = i;
            info.shape.desirability_number = type == types_.number();
        } else if (field == "others") {
            if (type != types_.list(types_.string())) return wrong(verdict, field, "list<string>", type);
            info.shape.others_field = i;
        } else {
            // Any other field is reported with the decision, when the decision can show it.
            if (!reportable(type)) {
                diags_.error("E0600", where,
                             fmt::format("field `{}` of the verdict `{}` has the type `{}`, which a decision cannot report", field, verdict.name,
                                         type_name(type)),
                             "a verdict's other fields are int, number, bool, string, an enum, a behaviour, a list of these or an "
                             "optional of one");
                return std::nullopt;
            }
            info.shape.verdict_fields.push_back(i);
        }
    }
    if (!outcome || !desirability)
        return fail(fmt::format("the verdict `{}` needs the fields `outcome` (an enum) and `desirability` (an int or a number)", verdict.name));
    info.shape.outcome_field = *outcome;
    info.shape.desirability_field = *desirability;
    return info;
}

std::vector<std::string> Checker::outcomes_of(std::uint32_t fn, Range where, bool* number) {
    auto info = evaluator_shape(fn, where, nullptr, true);
    if (!info) return {};
    if (number) *number = info->shape.desirability_number;
    std::vector<std::string> out;
    for (const EnumMember& m : p_.enums[info->shape.outcome_enum].members) out.push_back(m.name);
    return out;
}

void Checker::check_evaluator(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const ast::Property* named = property(d.properties, "evaluator");
    const auto fn = evaluator_of(d, s.module);
    if (!fn) {
        if (!named)
            diags_.error("E0382", s.range, fmt::format("governor `{}` has no evaluator", s.name),
                         "`import std.psrb;` for the paper's (Algorithm 1), or name a function with `evaluator: f;`");
        return;
    }
    auto shape = evaluator_shape(*fn, named ? named->value->range : s.range, property(d.properties, "assess"), false, s.module);
    if (!shape) return;
    shape->governor = static_cast<std::uint32_t>(&s - p_.symbols.data());
    // Its explanations must name this evaluator's outcomes.
    if (const ast::Property* p = property(d.properties, "explanations"); p && p->value->kind == ast::ExprKind::name) {
        for (std::uint32_t i : lookup_all(s.module, p->value->name.text)) {
            if (sym(i).kind != SymbolKind::explanations) continue;
            const auto theirs = evaluator_of(*sym(i).decl, sym(i).module);
            if (theirs && *theirs != *fn)
                diags_.error("E0388", p->value->range,
                             fmt::format("explanations `{}` are for the evaluator `{}`, but governor `{}` uses `{}`", sym(i).name,
                                         sym(*theirs).name, s.name, sym(*fn).name),
                             fmt::format("write `explanations {} for {} {{ … }}` with its outcomes", sym(i).name, sym(*fn).name));
        }
    }
    evaluators_.push_back(std::move(*shape));
}

}  // namespace ethos::check
