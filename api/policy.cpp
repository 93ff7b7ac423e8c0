// ethos::Policy: a policy loaded through the pipeline, its handles and what it declares.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "api/access.hpp"
#include "api/pipeline.hpp"
#include "engine/compiler/compiler.hpp"
#include "engine/governor/request.hpp"
#include "grammar/suggest.hpp"
#include "grammar/digest.hpp"

namespace ethos {

using detail::PolicyData;
using graph::InputType;

namespace detail {

std::string type_text(const governor::Program& p, const InputType& t) {
    std::string s;
    switch (t.kind) {
        case InputType::Kind::number: s = "number"; break;
        case InputType::Kind::integer: s = "int"; break;
        case InputType::Kind::boolean: s = "bool"; break;
        case InputType::Kind::string: s = "string"; break;
        case InputType::Kind::enumeration: s = p.enums[t.ref].name; break;
        case InputType::Kind::behaviour: s = "behaviour"; break;
        case InputType::Kind::record: s = p.records[t.ref].name; break;
        case InputType::Kind::list: s = "list<" + type_text(p, t.parts[0]) + ">"; break;
    }
    return t.optional ? s + "?" : s;
}

std::string path_of(const governor::Program& p, const Input& at) {
    std::string out = p.inputs.at(at.input).name;
    const InputType* t = &p.inputs[at.input].type;
    for (std::uint8_t i = 0; i < at.depth; ++i) {
        out += "." + p.records.at(t->ref).fields.at(at.path[i]);
        t = &t->parts.at(at.path[i]);
    }
    return out;
}

}  // namespace detail

namespace {

using detail::type_text;

// Numbers each scalar slot of an input (records are opened, lists are one slot).
void add_leaves(const governor::Program& p, const InputType& t, const std::string& path, std::vector<detail::Leaf>& out) {
    if (t.kind == InputType::Kind::record) {
        const graph::RecordDesc& r = p.records[t.ref];
        for (std::size_t i = 0; i < r.fields.size(); ++i) add_leaves(p, t.parts[i], path + "." + r.fields[i], out);
        return;
    }
    out.push_back({path, type_text(p, t)});
}

std::uint32_t leaf_count(const governor::Program& p, const InputType& t) {
    if (t.kind != InputType::Kind::record) return 1;
    std::uint32_t n = 0;
    for (const InputType& part : t.parts) n += leaf_count(p, part);
    return n;
}

std::string with_article(const std::string& noun) {
    return (noun.find_first_of("aeiouAEIOU") == 0 ? "an " : "a ") + noun;
}

Input::Type public_type(InputType::Kind k) {
    switch (k) {
        case InputType::Kind::number: return Input::Type::number;
        case InputType::Kind::integer: return Input::Type::integer;
        case InputType::Kind::boolean: return Input::Type::boolean;
        case InputType::Kind::string: return Input::Type::string;
        case InputType::Kind::enumeration: return Input::Type::enumeration;
        case InputType::Kind::behaviour: return Input::Type::behaviour;
        case InputType::Kind::record: return Input::Type::record;
        case InputType::Kind::list: return Input::Type::list;
    }
    return Input::Type::number;
}

Loaded<Policy> finish(pipeline::Checked checked, const std::string& root, const LoadOptions& options) {
    Loaded<Policy> out;
    out.problems = pipeline::problems(checked.diags, *checked.sources, &out.unlisted);
    if (!checked.ok()) return out;
    auto compiled = compiler::compile_governor(checked.programs.front(), *checked.sources, options.governor);
    if (!compiled) {
        out.problems.push_back(pipeline::compile_problem(root, compiled.error().message));
        return out;
    }
    auto data = std::make_shared<PolicyData>();
    data->sources = std::move(checked.sources);
    pipeline::GovernorOptions g;
    if (options.case_base) g.case_base = options.case_base->string();
    g.method = options.retrieval == Retrieval::brute_force ? kb::Method::brute_force : kb::Method::kd_tree;
    data->governor = pipeline::build_governor(std::move(compiled).value(), *data->sources, g);
    if (const auto& why = data->governor->knowledge_error(); why && options.require_knowledge) {
        out.problems.push_back(pipeline::knowledge_problem(*data->governor, *data->sources));
        return out;
    }
    detail::finish_policy(*data);
    out.value = detail::Access::make_policy(std::move(data));
    return out;
}

}  // namespace

namespace detail {

void finish_policy(PolicyData& data) {
    const governor::Program& p = data.program();
    Sha256 digest;
    for (std::size_t i = 0; i < data.sources->size(); ++i) {
        const SourceFile& f = data.sources->file(static_cast<std::uint32_t>(i));
        digest.add_framed(f.path()).add_framed(f.text());
    }
    digest.add_framed(p.name);
    if (const kb::CaseBase* cases = data.governor->case_base())
        digest.add_framed(cases->path).add_framed(cases->digest);
    else
        digest.add_framed(data.governor->knowledge_error().value_or(""));
    data.digest = "sha256:" + digest.hex();
    for (const graph::InputDesc& in : p.inputs) {
        data.first_leaf.push_back(static_cast<std::uint32_t>(data.leaves.size()));
        add_leaves(p, in.type, in.name, data.leaves);
    }
}

}  // namespace detail

namespace detail {

Result<const InputType*> resolve(const PolicyData& data, const Input& at) {
    if (at.policy != &data) return Error{"the input handle was resolved by another policy (or by none)"};
    const governor::Program& p = data.program();
    if (at.input >= p.inputs.size())
        return Error{fmt::format("the input handle is corrupt: its `input` is {}, but the policy has {} inputs", at.input, p.inputs.size())};
    const InputType* t = &p.inputs[at.input].type;
    std::string path = p.inputs[at.input].name;
    const auto corrupt = [&](const std::string& what) { return Error{fmt::format("the input handle of `{}` is corrupt: {}", path, what)}; };
    if (at.depth > std::size(at.path))
        return corrupt(fmt::format("its `depth` is {}, more than the {} levels its `path` holds", at.depth, std::size(at.path)));
    std::uint32_t leaf = data.first_leaf[at.input];
    for (std::uint8_t i = 0; i < at.depth; ++i) {
        const std::uint16_t f = at.path[i];
        if (t->kind != InputType::Kind::record)
            return corrupt(fmt::format("its `path[{}]` is {}, but `{}` is {}, which has no fields", i, f, path, with_article(type_text(p, *t))));
        const graph::RecordDesc& r = p.records[t->ref];
        if (f >= t->parts.size())
            return corrupt(fmt::format("its `path[{}]` is {}, but a {} has {} fields", i, f, r.name, t->parts.size()));
        for (std::uint16_t j = 0; j < f; ++j) leaf += leaf_count(p, t->parts[j]);
        path += "." + r.fields[f];
        t = &t->parts[f];
    }
    const InputType& scalar = t->kind == InputType::Kind::list ? t->parts[0] : *t;
    const std::uint32_t enumeration = scalar.kind == InputType::Kind::enumeration ? scalar.ref : Input::none;
    if (at.leaf != leaf) return corrupt(fmt::format("its `leaf` is {}, not {}", at.leaf, leaf));
    if (at.leaves != leaf_count(p, *t)) return corrupt(fmt::format("its `leaves` is {}, not {}", at.leaves, leaf_count(p, *t)));
    if (at.type != public_type(t->kind))
        return corrupt(fmt::format("its `type` is {}, not {}", static_cast<int>(at.type), static_cast<int>(public_type(t->kind))));
    if (at.optional != t->optional) return corrupt(fmt::format("its `optional` is {}, not {}", at.optional, t->optional));
    if (at.enumeration != enumeration)
        return corrupt(fmt::format("its `enumeration` is {}, not {}", at.enumeration,
                                   enumeration == Input::none ? std::string("Input::none") : std::to_string(enumeration)));
    return t;
}

}  // namespace detail

Policy::Policy(std::shared_ptr<const PolicyData> data) : data_(std::move(data)) {}

Loaded<Policy> Policy::load(const std::filesystem::path& file, const LoadOptions& options) {
    pipeline::Files files;
    files.roots = {file.string()};
    files.stdlib = options.stdlib;
    files.import_path = options.import_path;
    files.roots_regular_only = options.regular_file_only;
    files.warn_unused = false;
    return finish(pipeline::check(files), file.string(), options);
}

Loaded<Policy> Policy::load(std::vector<Source> sources, const LoadOptions& options) {
    if (sources.empty()) {
        Loaded<Policy> out;
        out.problems.push_back(pipeline::compile_problem("ethos", "no source was given: the first source is the policy's root"));
        return out;
    }
    pipeline::Files files;
    files.roots = {sources.front().name};
    files.stdlib = options.stdlib;
    files.import_path = options.import_path;
    files.warn_unused = false;
    for (Source& s : sources) files.memory.emplace_back(std::move(s.name), std::move(s.text));
    return finish(pipeline::check(files), files.roots.front(), options);
}

const std::string& Policy::name() const { return data_->program().name; }

Result<Input> Policy::input(std::string_view path) const {
    const governor::Program& p = data_->program();
    const std::string_view head = path.substr(0, path.find('.'));
    const auto it = std::find_if(p.inputs.begin(), p.inputs.end(), [&](const graph::InputDesc& in) { return in.name == head; });
    if (it == p.inputs.end()) {
        std::vector<std::string> names;
        for (const auto& in : p.inputs) names.push_back(in.name);
        return Error{fmt::format("the policy has no {}; its inputs are {}", named("input", head), fmt::join(names, ", "))};
    }
    Input h;
    h.policy = data_.get();
    h.input = static_cast<std::uint32_t>(it - p.inputs.begin());
    h.leaf = data_->first_leaf[h.input];
    const InputType* t = &it->type;
    std::string seen(head);
    std::size_t at = head.size();
    while (at < path.size()) {
        const std::size_t next = path.find('.', at + 1);
        const std::string_view field = path.substr(at + 1, next == std::string_view::npos ? std::string_view::npos : next - at - 1);
        if (t->kind != InputType::Kind::record)
            return Error{fmt::format("`{}` is {}, which has no fields (no {})", seen, with_article(type_text(p, *t)),
                                     field.empty() ? std::string("field with an empty name") : fmt::format("`{}`", field))};
        const graph::RecordDesc& r = p.records[t->ref];
        const auto f = std::find(r.fields.begin(), r.fields.end(), field);
        if (f == r.fields.end())
            return Error{fmt::format("`{}` is {}, which has no {}; its fields are {}", seen, with_article(r.name), named("field", field), fmt::join(r.fields, ", "))};
        if (h.depth == std::size(h.path)) return Error{fmt::format("`{}`: fields nest deeper than {} levels", path, std::size(h.path))};
        const auto index = static_cast<std::size_t>(f - r.fields.begin());
        for (std::size_t i = 0; i < index; ++i) h.leaf += leaf_count(p, t->parts[i]);
        h.path[h.depth++] = static_cast<std::uint16_t>(index);
        t = &t->parts[index];
        seen += "." + std::string(field);
        at = next == std::string_view::npos ? path.size() : next;
    }
    h.type = public_type(t->kind);
    h.optional = t->optional;
    h.leaves = leaf_count(p, *t);
    const InputType& scalar = t->kind == InputType::Kind::list ? t->parts[0] : *t;
    if (scalar.kind == InputType::Kind::enumeration) h.enumeration = scalar.ref;
    return h;
}

Result<Member> Policy::member(const Input& input, std::string_view name) const {
    const governor::Program& p = data_->program();
    auto t = detail::resolve(*data_, input);
    if (!t) return t.error();
    if (input.enumeration == Input::none)
        return Error{fmt::format("`{}` is {}, not an enumeration", detail::path_of(p, input), with_article(type_text(p, *t.value())))};
    const graph::EnumDesc& e = p.enums[input.enumeration];
    for (std::uint32_t m = 0; m < e.members.size(); ++m)
        if (e.members[m] == name || e.labels[m] == name) return Member{data_.get(), input.enumeration, m};
    return Error{fmt::format("{} has no {}; its members are {}", e.name, named("member", name), fmt::join(e.members, ", "))};
}

Result<Behaviour> Policy::behaviour(std::string_view name) const {
    const governor::Program& p = data_->program();
    if (auto b = p.behaviour(std::string(name))) return Behaviour{*b};
    return Error{fmt::format("the policy has no {}; its behaviours are {}", named("behaviour", name), fmt::join(p.behaviours, ", "))};
}

Result<Character> Policy::character(std::string_view name) const {
    const governor::Program& p = data_->program();
    auto traits = governor::character_traits(p, std::string(name));
    if (!traits) return traits.error();
    return Character{std::string(name), std::move(traits).value()};
}

Result<Character> Policy::character(std::span<const double> traits) const {
    const governor::Program& p = data_->program();
    if (traits.size() != p.traits.size())
        return Error{fmt::format("a character of this policy has {} traits ({}), not {}", p.traits.size(), fmt::join(this->traits(), ", "),
                                 traits.size())};
    for (std::size_t i = 0; i < traits.size(); ++i)
        if (auto why = governor::trait_problem(p.traits[i], traits[i])) return Error{fmt::format("trait `{}`: {}", p.traits[i].name, *why)};
    return Character{"custom", std::vector<double>(traits.begin(), traits.end())};
}

std::vector<std::string> Policy::inputs() const {
    std::vector<std::string> out;
    for (const auto& in : data_->program().inputs) out.push_back(in.name);
    return out;
}

std::vector<std::string> Policy::behaviours() const { return data_->program().behaviours; }

std::vector<std::string> Policy::characters() const {
    std::vector<std::string> out;
    for (const auto& c : data_->program().characters) out.push_back(c.name);
    return out;
}

std::vector<std::string> Policy::traits() const {
    std::vector<std::string> out;
    for (const auto& t : data_->program().traits) out.push_back(t.name);
    return out;
}

std::vector<std::string> Policy::trait_levels(std::size_t i) const {
    const auto& traits = data_->program().traits;
    return i < traits.size() ? traits[i].levels : std::vector<std::string>{};
}

std::vector<std::string> Policy::values() const {
    std::vector<std::string> out;
    for (const auto& v : data_->program().values) out.push_back(v.name);
    return out;
}

std::string_view Policy::behaviour_name(Behaviour b) const {
    const auto& names = data_->program().behaviours;
    return b.index < names.size() ? std::string_view(names[b.index]) : std::string_view();
}

const std::optional<std::string>& Policy::knowledge_error() const { return data_->governor->knowledge_error(); }
const std::string& Policy::digest() const { return data_->digest; }

}  // namespace ethos
