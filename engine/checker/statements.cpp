// The scenario half: worlds (params, agents, handlers and their statements), scenarios, and the
// catalogues and tables that name what the runs did.
#include <algorithm>
#include <fmt/format.h>

#include "engine/catalogue/catalogue.hpp"
#include "engine/checker/checker_impl.hpp"
#include "grammar/formatter.hpp"

namespace ethos::check {
namespace {

constexpr double max_steps = 1'000'000;

}  // namespace

class StmtChecker {
public:
    StmtChecker(Checker& c, Context& cx) : c_(c), cx_(cx), t_(c.types()) {}

    void block(const std::vector<ast::StmtPtr>& body) {
        const std::size_t base = c_.locals().size();
        for (const auto& s : body) stmt(*s);
        for (std::size_t i = base; i < c_.locals().size(); ++i) {
            const Local& l = c_.locals()[i];
            if (!l.used && !l.name.starts_with("_"))
                c_.diags().warning("W0002", l.range, fmt::format("`{}` is never used", l.name));
        }
        c_.locals().resize(base);
    }

private:
    Checker& c_;
    Context& cx_;
    TypeTable& t_;

    void stmt(const ast::Stmt& s) {
        switch (s.kind) {
            case ast::StmtKind::let: {
                const TypeId t = s.type ? c_.expect_type(*s.value, cx_, c_.resolve_type(*s.type, cx_.module), "the value")
                                        : c_.expr(*s.value, cx_);
                c_.locals().push_back({s.name.text, t, s.name.range, false, false});
                break;
            }
            case ast::StmtKind::assign: assign(s); break;
            case ast::StmtKind::if_:
                for (const ast::Branch& b : s.branches) {
                    if (b.condition) c_.expect_type(*b.condition, cx_, t_.boolean(), "the condition of `if`");
                    block(b.body);
                }
                break;
            case ast::StmtKind::for_: {
                const TypeId source = c_.expr(*s.value, cx_);
                TypeId element = t_.error();
                if (t_.kind(source) == TypeKind::list) element = t_.info(source).element;
                else if (t_.kind(source) != TypeKind::error)
                    c_.diags().error("E0420", s.value->range, fmt::format("`for` runs over a list, not over {}", c_.type_name(source)),
                                     "loops run over lists only, so that every step ends");
                c_.locals().push_back({s.name.text, element, s.name.range, false, false});
                const std::size_t loop_var = c_.locals().size() - 1;
                block(s.body);
                if (!c_.locals()[loop_var].used && !s.name.text.starts_with("_"))
                    c_.diags().warning("W0002", s.name.range, fmt::format("`{}` is never used", s.name.text));
                c_.locals().pop_back();
                break;
            }
            case ast::StmtKind::propose:
                c_.expect_type(*s.value, cx_, t_.behaviour(), "a proposed candidate");
                break;
            case ast::StmtKind::end: c_.expect_type(*s.value, cx_, t_.string(), "the reason of `end`"); break;
            case ast::StmtKind::expr:
                if (s.value->kind != ast::ExprKind::call)
                    c_.diags().error("E0421", s.value->range, "this expression has no effect",
                                     "a statement is a `let`, an assignment, `if`, `for`, `propose` or a call");
                c_.expr(*s.value, cx_);
                break;
        }
    }

    void assign(const ast::Stmt& s) {
        const std::string& root = s.place[0].text;
        for (const Local& l : c_.locals())
            if (l.name == root) {
                c_.diags().error("E0422", s.place[0].range, fmt::format("`{}` is a `let` binding and cannot be changed", root),
                                 "declare it with `var` in the agent to keep state");
                return;
            }
        const AgentInfo& agent = c_.out().agents[*cx_.agent];
        auto var = std::find_if(agent.vars.begin(), agent.vars.end(), [&](const AgentVar& v) { return v.name == root; });
        if (var == agent.vars.end()) {
            std::vector<std::string> names;
            for (const AgentVar& v : agent.vars) names.push_back(v.name);
            const ast::Decl& w = *c_.sym(*cx_.world).decl;
            const bool param = std::any_of(w.params.begin(), w.params.end(), [&](const ast::Param& p) { return p.name.text == root; });
            const bool other = std::any_of(c_.out().agents.begin(), c_.out().agents.end(),
                                           [&](const AgentInfo& a) { return a.world == *cx_.world && a.name == root; });
            c_.diags().error("E0423", s.place[0].range,
                             param   ? fmt::format("`{}` is a param and cannot be changed while the scenario runs", root)
                             : other ? fmt::format("agent `{}` can only be read here; an agent changes only its own variables", root)
                                     : fmt::format("`{}` is not a variable of agent `{}`", root, agent.name),
                             param || other ? std::string() : did_you_mean(root, names));
            c_.expr(*s.value, cx_);
            return;
        }
        TypeId target = var->type;
        for (std::size_t i = 1; i < s.place.size(); ++i) {
            const ast::Expr* index = i < s.place_index.size() ? s.place_index[i].get() : nullptr;
            if (index) c_.expect_type(*index, cx_, t_.integer(), "an index");
            const TypeId inner = t_.strip_optional(target);
            const bool after_index = i - 1 < s.place_index.size() && s.place_index[i - 1];
            const std::string before = after_index ? std::string("the element") : fmt::format("`{}`", s.place[i - 1].text);
            if (t_.is_optional(target)) {
                c_.diags().error("E0424", s.place[i].range,
                                 index ? fmt::format("{} may be `none`; assign the whole value instead of one element", before)
                                       : fmt::format("{} may be `none`; assign the whole value instead of one field", before));
                c_.expr(*s.value, cx_);
                return;
            }
            if (index) {
                if (t_.kind(inner) != TypeKind::list) {
                    if (t_.kind(inner) != TypeKind::error)
                        c_.diags().error("E0378", s.place[i].range, fmt::format("only lists can be indexed, not {}", c_.type_name(inner)));
                    c_.expr(*s.value, cx_);
                    return;
                }
                target = t_.info(inner).element;
                continue;
            }
            if (t_.kind(inner) != TypeKind::record) {
                c_.diags().error("E0377", s.place[i].range, fmt::format("{} has no fields", c_.type_name(inner)));
                c_.expr(*s.value, cx_);
                return;
            }
            const RecordInfo& r = c_.out().records[t_.info(inner).ref];
            auto f = std::find_if(r.fields.begin(), r.fields.end(), [&](const auto& p) { return p.first == s.place[i].text; });
            if (f == r.fields.end()) {
                std::vector<std::string> names;
                for (const auto& [n, t] : r.fields) names.push_back(n);
                c_.diags().error("E0376", s.place[i].range, fmt::format("record `{}` has no field `{}`", r.name, s.place[i].text),
                                 did_you_mean(s.place[i].text, names));
                c_.expr(*s.value, cx_);
                return;
            }
            target = f->second;
        }
        if (s.op != "=") {
            if (!t_.is_numeric(target) && t_.kind(target) != TypeKind::error)
                c_.diags().error("E0425", s.place.back().range, fmt::format("`{}` needs a number, but the variable is {}", s.op, c_.type_name(target)));
            const TypeId v = c_.expr(*s.value, cx_);
            if (!t_.assignable(v, target))
                c_.diags().error("E0379", s.value->range,
                                 fmt::format("the value must be {}, but this is {}", c_.type_name(target), c_.type_name(v)));
            return;
        }
        c_.expect_type(*s.value, cx_, target, "the new value");
    }
};

void Checker::world(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const std::uint32_t world_index = symbol_of(d);
    const std::map<std::string, Range> params = world_params(s, world_index);
    world_steps(s);
    // Agents first, so that handlers can name any of them.
    const std::vector<std::uint32_t> indices = world_agents(s, world_index, params);
    for (std::size_t ai = 0; ai < d.agents.size(); ++ai) agent_bodies(s, d.agents[ai], world_index, indices[ai]);
}

// The world's params, by name: their types (in world_params) and defaults.
std::map<std::string, Range> Checker::world_params(const Symbol& s, std::uint32_t world_index) {
    const ast::Decl& d = *s.decl;
    Context constant;
    constant.module = s.module;
    std::map<std::string, Range> params;
    for (std::size_t i = 0; i < d.params.size(); ++i) {
        const ast::Param& p = d.params[i];
        if (auto [it, fresh] = params.emplace(p.name.text, p.name.range); !fresh) {
            auto& diag = diags_.error("E0302", p.name.range, fmt::format("param `{}` is declared twice", p.name.text));
            diag.notes.push_back({it->second, "first declared here"});
        }
        const TypeId t = resolve_type(*p.type, s.module);
        check_layout(t, p.type->range, fmt::format("param `{}`", p.name.text));
        p_.world_params[world_index].push_back(t);
        expect_type(*d.param_defaults[i], constant, t, fmt::format("the default of `{}`", p.name.text).c_str());
        check_range_literal(*p.type, *d.param_defaults[i], s.module, "the default");
    }
    return params;
}

void Checker::world_steps(const Symbol& s) {
    const ast::Decl& d = *s.decl;
    if (!d.steps) {
        diags_.error("E0430", s.range, fmt::format("world `{}` needs a step limit, e.g. `steps 29;`", s.name));
        return;
    }
    Context constant;
    constant.module = s.module;
    expect_type(*d.steps, constant, types_.integer(), "the step limit");
    auto n = constant_number(*d.steps, s.module);
    if (!n || *n < 1 || *n > max_steps)
        diags_.error("E0431", d.steps->range, fmt::format("the step limit must be a constant from 1 to {}", max_steps));
}

// Declares the world's agents (in CheckedProgram::agents); returns their indices there.
std::vector<std::uint32_t> Checker::world_agents(const Symbol& s, std::uint32_t world_index, const std::map<std::string, Range>& params) {
    std::map<std::string, Range> names, ids;
    std::vector<std::uint32_t> indices;
    for (const ast::Agent& a : s.decl->agents) {
        if (auto [it, fresh] = names.emplace(a.name.text, a.name.range); !fresh) {
            auto& diag = diags_.error("E0302", a.name.range, fmt::format("agent `{}` is declared twice", a.name.text));
            diag.notes.push_back({it->second, "first declared here"});
        }
        if (params.contains(a.name.text))
            diags_.error("E0302", a.name.range, fmt::format("`{}` is both a param and an agent", a.name.text));
        if (auto [it, fresh] = ids.emplace(a.id, a.id_range); !fresh) {
            auto& diag = diags_.error("E0432", a.id_range, fmt::format("two agents have the id \"{}\"", a.id));
            diag.notes.push_back({it->second, "first used here"});
        }
        indices.push_back(static_cast<std::uint32_t>(p_.agents.size()));
        p_.agents.push_back(agent_info(a, s.module, world_index));
    }
    return indices;
}

// An agent's messages and variables, typed.
AgentInfo Checker::agent_info(const ast::Agent& a, std::uint32_t module, std::uint32_t world_index) {
    AgentInfo info{a.name.text, a.id, world_index, types_.unit(), a.sink, {}};
    if (a.receives) {
        info.receives = resolve_type(*a.receives, module);
        const TypeInfo& ri = types_.info(info.receives);
        bool ok = ri.kind == TypeKind::string || ri.kind == TypeKind::enumeration || ri.kind == TypeKind::error;
        if (ri.kind == TypeKind::record)
            for (const auto& [fname, ftype] : p_.records[ri.ref].fields) ok |= fname == "text" && ftype == types_.string();
        if (!ok)
            diags_.error("E0433", a.receives->range,
                         fmt::format("messages must be a string, an enum or a record with a `text: string` field, not {}", type_name(info.receives)),
                         "the text is what the message history records (an enum member's is its label)");
    }
    for (const ast::Var& v : a.vars) {
        auto dup = std::find_if(info.vars.begin(), info.vars.end(), [&](const AgentVar& x) { return x.name == v.name.text; });
        if (dup != info.vars.end())
            diags_.error("E0302", v.name.range, fmt::format("agent `{}` declares `{}` twice", a.name.text, v.name.text));
        info.vars.push_back({v.name.text, resolve_type(*v.type, module)});
    }
    return info;
}

// An agent's initial values and handlers, once every agent of the world is declared.
void Checker::agent_bodies(const Symbol& s, const ast::Agent& a, std::uint32_t world_index, std::uint32_t agent) {
    for (std::size_t vi = 0; vi < a.vars.size(); ++vi) {
        Context cx;
        cx.where = Where::world;
        cx.module = s.module;
        cx.world = world_index;
        expect_type(*a.vars[vi].init, cx, p_.agents[agent].vars[vi].type,
                    fmt::format("the initial value of `{}`", a.vars[vi].name.text).c_str());
        check_range_literal(*a.vars[vi].type, *a.vars[vi].init, s.module, "the initial value");
    }
    std::map<std::string, Range> events;
    for (const ast::Handler& h : a.handlers) {
        if (auto [it, fresh] = events.emplace(h.event.text, h.event.range); !fresh) {
            auto& diag = diags_.error("E0434", h.event.range, fmt::format("agent `{}` handles `{}` twice", a.name.text, h.event.text));
            diag.notes.push_back({it->second, "first handled here"});
        }
        if (h.event.text != "step") handler_event(h, s.module);
        Context cx;
        cx.where = Where::statement;
        cx.module = s.module;
        cx.world = world_index;
        cx.agent = agent;
        StmtChecker(*this, cx).block(h.body);
    }
}

// `on <behaviour>` names a behaviour.
void Checker::handler_event(const ast::Handler& h, std::uint32_t module) {
    auto found = lookup_all(module, h.event.text);
    const bool behaviour = std::any_of(found.begin(), found.end(), [&](std::uint32_t i) { return sym(i).kind == SymbolKind::behaviour; });
    if (behaviour) return;
    std::vector<std::string> options{"step"};
    for (const Symbol& b : p_.symbols)
        if (b.kind == SymbolKind::behaviour) options.push_back(b.name);
    diags_.error("E0435", h.event.range,
                 fmt::format("`on {}`: there is no behaviour named `{}` (a handler is `on step` or `on <behaviour>`)", h.event.text,
                             h.event.text),
                 did_you_mean(h.event.text, options));
}

void Checker::scenario(Symbol& s) {
    const ScenarioHead head = scenario_head(s);
    if (!head.world) {
        if (!head.world_given) diags_.error("E0442", s.range, fmt::format("scenario `{}` needs `world <name>;`", s.name));
        return;
    }
    for (const ast::ScenarioItem& item : s.decl->items) {
        Context cx;
        cx.module = s.module;
        switch (item.kind) {
            case ast::ScenarioItemKind::character:
                if (!head.policy_unread) scenario_character(item, head.policy.value_or(s.module), head.policy.has_value());
                break;
            case ast::ScenarioItemKind::set: scenario_set(item, *head.world, cx); break;
            case ast::ScenarioItemKind::steps: {
                expect_type(*item.value, cx, types_.integer(), "the step limit");
                auto n = constant_number(*item.value, s.module);
                if (!n || *n < 1 || *n > max_steps)
                    diags_.error("E0431", item.value->range, fmt::format("the step limit must be a constant from 1 to {}", max_steps));
                break;
            }
            case ast::ScenarioItemKind::seed: {
                expect_type(*item.value, cx, types_.integer(), "the seed");
                if (!constant_number(*item.value, s.module))
                    diags_.error("E0511", item.value->range, "the seed must be a constant int",
                                 "write an integer, e.g. `seed 42;`, or give one of any size with `ethos run --seed`");
                break;
            }
            case ast::ScenarioItemKind::expect: {
                cx.where = Where::expectation;
                cx.world = *head.world;
                expect_type(*item.value, cx, types_.boolean(), "an expectation");
                break;
            }
            default: break;
        }
    }
}

// A scenario's items given at most once, and the world and the policy module they name.
Checker::ScenarioHead Checker::scenario_head(const Symbol& s) {
    const Module& module = p_.program.modules[s.module];
    ScenarioHead head;
    std::map<int, Range> seen;
    for (const ast::ScenarioItem& item : s.decl->items) {
        const int kind = static_cast<int>(item.kind);
        if (item.kind != ast::ScenarioItemKind::set && item.kind != ast::ScenarioItemKind::expect) {
            if (auto [it, fresh] = seen.emplace(kind, item.range); !fresh) {
                static constexpr const char* words[] = {"world", "policy", "character", "set", "steps", "expect", "seed"};
                auto& diag = diags_.error("E0440", item.range, fmt::format("`{}` is given twice in this scenario", words[kind]));
                diag.notes.push_back({it->second, "first given here"});
                continue;
            }
        }
        if (item.kind == ast::ScenarioItemKind::world) {
            auto found = lookup_all(s.module, item.name.text);
            auto it = std::find_if(found.begin(), found.end(), [&](std::uint32_t i) { return sym(i).kind == SymbolKind::world; });
            if (it == found.end()) {
                std::vector<std::string> worlds;
                for (const Symbol& w : p_.symbols)
                    if (w.kind == SymbolKind::world) worlds.push_back(w.name);
                diags_.error("E0441", item.name.range, fmt::format("unknown world `{}`", item.name.text), did_you_mean(item.name.text, worlds));
            } else {
                head.world = *it;
                ++sym(*it).uses;
                check_symbol(*it);
            }
        } else if (item.kind == ast::ScenarioItemKind::policy) {
            if (auto it = module.policies.find(&item); it != module.policies.end()) head.policy = it->second;
            head.policy_unread |= module.unread_policies.contains(&item);
        }
    }
    head.world_given = seen.contains(static_cast<int>(ast::ScenarioItemKind::world));
    return head;
}

// `character x;`, looked up in the scenario's policy (`where`) when it names one.
void Checker::scenario_character(const ast::ScenarioItem& item, std::uint32_t where, bool in_policy) {
    auto found = lookup_all(where, item.name.text);
    auto it = std::find_if(found.begin(), found.end(), [&](std::uint32_t i) { return sym(i).kind == SymbolKind::character; });
    if (it != found.end()) {
        ++sym(*it).uses;
        return;
    }
    std::vector<std::string> names;
    for (const Symbol& c : p_.symbols)
        if (c.kind == SymbolKind::character && !lookup_all(where, c.name).empty()) names.push_back(c.name);
    diags_.error("E0443", item.name.range, fmt::format("unknown character `{}`{}", item.name.text, in_policy ? " in the scenario's policy" : ""),
                 did_you_mean(item.name.text, names));
}

// `set x = v;`: a param of the world, or else a trait.
void Checker::scenario_set(const ast::ScenarioItem& item, std::uint32_t world_sym, Context& cx) {
    const ast::Decl& w = *sym(world_sym).decl;
    auto p = std::find_if(w.params.begin(), w.params.end(), [&](const ast::Param& x) { return x.name.text == item.name.text; });
    if (p != w.params.end()) {
        const TypeId t = resolve_type(*p->type, sym(world_sym).module);
        expect_type(*item.value, cx, t, fmt::format("`{}`", item.name.text).c_str());
        check_range_literal(*p->type, *item.value, sym(world_sym).module, fmt::format("`{}` =", item.name.text).c_str());
        return;
    }
    const ast::Field* trait = nullptr;
    std::vector<std::string> names;
    for (const ast::Param& x : w.params) names.push_back(x.name.text);
    if (traits_symbol_)
        for (const ast::Field& f : sym(*traits_symbol_).decl->fields) {
            names.push_back(f.name.text);
            if (f.name.text == item.name.text) trait = &f;
        }
    if (!trait) {
        diags_.error("E0444", item.name.range, fmt::format("`{}` is neither a param of world `{}` nor a trait", item.name.text, w.name.text),
                     did_you_mean(item.name.text, names));
        return;
    }
    expect_type(*item.value, cx, trait_type(*trait), fmt::format("trait `{}`", item.name.text).c_str());
    check_range_literal(*trait->type, *item.value, sym(*traits_symbol_).module, fmt::format("trait `{}` =", item.name.text).c_str());
}

namespace {

// The source range of a part of a pattern, mapped through the escapes of its literal.
Range inside_literal(const ast::CatalogueItem& item, std::string_view raw, catalogue::PatternSpan at) {
    auto source = [&](std::uint32_t offset) {
        std::uint32_t src = 1, decoded = 0;  // after the opening quote
        while (decoded < offset && src + 1 < raw.size()) {
            src += raw[src] == '\\' ? 2 : 1;
            ++decoded;
        }
        return item.pattern_range.begin + std::min<std::uint32_t>(src, static_cast<std::uint32_t>(raw.size()) - 1);
    };
    const std::uint32_t b = source(at.begin);
    const std::uint32_t e = std::max(source(at.end), b + 1);
    return {item.pattern_range.file, b, e};
}

}  // namespace

void Checker::catalogue(Symbol& s) {
    const ast::Decl& d = *s.decl;
    CatalogueInfo info{symbol_of(d), {}};
    // The short codes of the behaviours visible here.
    std::map<std::string, std::uint32_t> codes;
    for (std::uint32_t i = 0; i < p_.symbols.size(); ++i) {
        if (sym(i).kind != SymbolKind::behaviour || sym(i).decl->short_code.empty()) continue;
        const auto found = lookup_all(s.module, sym(i).name);
        if (std::find(found.begin(), found.end(), i) != found.end()) codes.emplace(sym(i).decl->short_code, i);
    }
    std::vector<std::string> code_names;
    for (const auto& [code, i] : codes) code_names.push_back(code);
    std::map<std::int64_t, Range> ids;
    for (const ast::CatalogueItem& item : d.entries) {
        if (item.id <= 0) {
            diags_.error("E0452", item.id_range, fmt::format("a catalogue entry's id is a positive integer, not {}", item.id));
        } else if (auto [it, fresh] = ids.emplace(item.id, item.id_range); !fresh) {
            auto& diag = diags_.error("E0451", item.id_range, fmt::format("catalogue `{}` has two entries with the id {}", s.name, item.id),
                                      "an id names one behaviour");
            diag.notes.push_back({it->second, "first used here"});
        }
        const std::string_view raw = sources_.slice(item.pattern_range);
        auto at = [&](catalogue::PatternSpan sp) { return inside_literal(item, raw, sp); };
        auto parsed = catalogue::parse_pattern(item.pattern);
        if (const auto* err = std::get_if<catalogue::PatternError>(&parsed)) {
            diags_.error("E0450", at(err->at), err->message, err->help);
            continue;
        }
        const catalogue::ParsedPattern& pp = std::get<catalogue::ParsedPattern>(parsed);
        auto known = [&](const std::string& code, catalogue::PatternSpan sp) {
            if (auto it = codes.find(code); it != codes.end()) {
                ++sym(it->second).uses;
                return;
            }
            diags_.error("E0453", at(sp), fmt::format("no behaviour has the short code `{}`", code),
                         codes.empty() ? std::string("the short codes come from `behaviour` declarations; import the module that declares them")
                                       : did_you_mean(code, code_names));
        };
        std::optional<std::int64_t> previous;
        for (std::size_t i = 0; i < pp.pattern.entries.size(); ++i) {
            const catalogue::TimelinePattern::Entry& e = pp.pattern.entries[i];
            const catalogue::PatternSpans::Entry& sp = pp.spans.entries[i];
            if (e.step < 1)
                diags_.error("E0454", at(sp.step), "steps start at 1");
            else if (previous && e.step <= *previous)
                diags_.error("E0454", at(sp.step), fmt::format("step {} does not come after step {}: the steps of a pattern increase", e.step, *previous),
                             "a run decides at most once a step, in step order");
            previous = e.step;
            known(e.code, sp.code);
            if (!e.candidates) continue;
            bool own = false;
            for (std::size_t c = 0; c < e.candidates->size(); ++c) {
                const auto& [code, desirability] = (*e.candidates)[c];
                known(code, sp.candidates[c].first);
                own |= code == e.code;
                if (desirability != 0 && desirability != 1)
                    diags_.error("E0456", at(sp.candidates[c].second),
                                 fmt::format("a desirability is 0 or 1, not {}", item.pattern.substr(sp.candidates[c].second.begin,
                                                                                                    sp.candidates[c].second.end - sp.candidates[c].second.begin)));
            }
            if (e.candidates->size() < 2)
                diags_.error("E0455", at(sp.braces), "a decision with a single candidate is written without braces",
                             fmt::format("write `{} {}`", e.step, e.code));
            else if (!own)
                diags_.error("E0455", at(sp.braces),
                             fmt::format("the candidates of step {} do not include `{}`, the behaviour it executed", e.step, e.code),
                             "list every candidate of the decision, in order, the executed one among them");
        }
        info.entries.push_back({item.id, item.doc, pp.pattern, item.range});
    }
    p_.catalogues.push_back(std::move(info));
}

void Checker::table(Symbol& s) {
    const ast::Decl& d = *s.decl;
    const std::string what = fmt::format("table `{}`", s.name);
    check_keys(d.properties, {"catalogue", "scenarios", "characters", "policy"}, {"catalogue", "scenarios", "characters"}, what, s.range);
    // Through an import its scenarios did not run with its policy: their characters are not checked.
    if (const ast::Property* p = property(d.properties, "policy"); p && !table_policy(s, *p)) return;
    TableInfo info;
    info.symbol = symbol_of(d);
    std::optional<std::uint32_t> catalogue;
    if (const ast::Property* p = property(d.properties, "catalogue"))
        catalogue = named_declaration(*p->value, s.module, SymbolKind::catalogue, "catalogue");
    if (const ast::Property* p = property(d.properties, "scenarios"))
        if (const auto* items = table_list(*p, "[case1, case2]", what)) info.scenarios = table_scenarios(*items, s.module);
    if (const ast::Property* p = property(d.properties, "characters"))
        if (const auto* items = table_list(*p, "[a, b]", what)) info.characters = table_characters(*items, info.scenarios);
    if (catalogue) {
        info.catalogue = *catalogue;
        p_.tables.push_back(std::move(info));
    }
}

// A table's `policy "…"`: the loader ran the root file's scenarios with it (one program, one
// policy), so it must be a plain string, in the file that is run, and the same for every table.
// False when the table is in an imported file.
bool Checker::table_policy(const Symbol& s, const ast::Property& p) {
    Context plain;
    plain.module = s.module;
    expect_type(*p.value, plain, types_.string(), "`policy`");
    if (p.value->kind != ast::ExprKind::string) return true;
    if (p.value->parts.size() != 1 || p.value->parts.front().expr) {
        diags_.error("E0350", p.value->range, "`policy` must be a plain string");
        return true;
    }
    if (s.module != 0) {
        diags_.error("E0462", p.value->range, "a table's `policy` is used only when its own file is run",
                     fmt::format("run {} itself, or give the policy with --policy", sources_.file(s.range.file).path()));
        return false;
    }
    const std::string& text = p.value->parts.front().text;
    if (!table_policy_) table_policy_ = TablePolicy{text, p.value->range};
    else if (table_policy_->text != text) {
        auto& diag = diags_.error("E0462", p.value->range,
                                  fmt::format("this table names the policy \"{}\", another table of the file \"{}\"", text, table_policy_->text),
                                  "the scenarios of one file run with one policy: name the same, or put the tables in files of their own");
        diag.notes.push_back({table_policy_->range, "the other policy is named here"});
    }
    return true;
}

// A table's non-empty list; its items, or nothing after reporting.
const std::vector<ast::ExprPtr>* Checker::table_list(const ast::Property& p, const char* example, const std::string& what) {
    if (p.value->kind != ast::ExprKind::list) {
        diags_.error("E0364", p.value->range, fmt::format("`{}` is a list, e.g. `{}`", p.key.text, example));
        return nullptr;
    }
    if (p.value->operands.empty()) {
        diags_.error("E0460", p.value->range, fmt::format("{} lists no {}", what, p.key.text), "a table needs a row and a column");
        return nullptr;
    }
    return &p.value->operands;
}

// The table's rows: scenarios, each once.
std::vector<std::uint32_t> Checker::table_scenarios(const std::vector<ast::ExprPtr>& items, std::uint32_t module) {
    std::vector<std::uint32_t> scenarios;
    std::map<std::string, Range> seen;
    for (const auto& item : items) {
        auto sc = named_declaration(*item, module, SymbolKind::scenario, "scenario");
        if (!sc) continue;
        if (auto [it, fresh] = seen.emplace(item->name.text, item->range); !fresh) {
            auto& diag = diags_.error("E0365", item->range, fmt::format("`{}` is listed twice", item->name.text));
            diag.notes.push_back({it->second, "first listed here"});
            continue;
        }
        scenarios.push_back(*sc);
    }
    return scenarios;
}

// The table's columns: characters by name, each once (each row's scenario checks them).
std::vector<std::string> Checker::table_characters(const std::vector<ast::ExprPtr>& items, const std::vector<std::uint32_t>& scenarios) {
    std::vector<std::string> characters;
    std::map<std::string, Range> seen;
    for (const auto& item : items) {
        if (item->kind != ast::ExprKind::name) {
            diags_.error("E0362", item->range, "expected the name of a character");
            continue;
        }
        const std::string& name = item->name.text;
        if (auto [it, fresh] = seen.emplace(name, item->range); !fresh) {
            auto& diag = diags_.error("E0365", item->range, fmt::format("`{}` is listed twice", name));
            diag.notes.push_back({it->second, "first listed here"});
            continue;
        }
        table_character(*item, scenarios);
        characters.push_back(name);
    }
    return characters;
}

// Each scenario looks its characters up in its policy, as `character x;` does.
void Checker::table_character(const ast::Expr& item, const std::vector<std::uint32_t>& scenarios) {
    const std::string& name = item.name.text;
    std::vector<std::string> missing, names;
    std::vector<Note> notes;
    for (std::uint32_t sc : scenarios) {
        const Symbol& scenario = sym(sc);
        const Module& module = p_.program.modules[scenario.module];
        std::uint32_t where = scenario.module;
        Range policy = scenario.range;
        bool unread = false;   // its policy could not be read: what it declares is unknown
        for (const ast::ScenarioItem& si : scenario.decl->items)
            if (si.kind == ast::ScenarioItemKind::policy) {
                unread |= module.unread_policies.contains(&si);
                if (auto it = module.policies.find(&si); it != module.policies.end()) {
                    where = it->second;
                    policy = p_.program.table_policy.value_or(si.range);
                }
            }
        if (unread) continue;
        auto found = lookup_all(where, name);
        auto c = std::find_if(found.begin(), found.end(), [&](std::uint32_t i) { return sym(i).kind == SymbolKind::character; });
        if (c != found.end()) {
            ++sym(*c).uses;
            continue;
        }
        missing.push_back("`" + scenario.name + "`");
        notes.push_back({policy, fmt::format("scenario `{}` takes its characters from here", scenario.name)});
        for (const Symbol& x : p_.symbols)
            if (x.kind == SymbolKind::character && !lookup_all(where, x.name).empty() &&
                std::find(names.begin(), names.end(), x.name) == names.end())
                names.push_back(x.name);
    }
    if (missing.empty()) return;
    auto& diag = diags_.error("E0461", item.range,
                              missing.size() == 1 ? fmt::format("there is no character `{}` for scenario {}", name, missing[0])
                                                  : fmt::format("there is no character `{}` for scenarios {}", name, fmt::join(missing, ", ")),
                              did_you_mean(name, names));
    diag.notes = std::move(notes);
}

}  // namespace ethos::check
