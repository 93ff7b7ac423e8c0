// Looking the registry up by name, and its names as messages list them. Nothing here names a
// kind or a transform: the entries are in feature_kinds.hpp.
#include "engine/knowledge/feature_kinds.hpp"

namespace ethos::kb {

std::optional<Kind> kind_named(std::string_view name) {
    for (const KindEntry& k : kinds)
        if (k.name == name) return k.kind;
    return std::nullopt;
}

std::optional<Transform> transform_named(std::string_view name) {
    for (const TransformEntry& t : transforms)
        if (t.name == name) return t.transform;
    return std::nullopt;
}

std::vector<std::string> kind_names() {
    std::vector<std::string> out;
    for (const KindEntry& k : kinds) out.emplace_back(k.name);
    return out;
}

std::vector<std::string> transform_names() {
    std::vector<std::string> out;
    for (const TransformEntry& t : transforms) out.emplace_back(t.name);
    return out;
}

std::string listed(const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
        out += names[i];
    }
    return out;
}

std::string kinds_with_transforms() {
    std::vector<std::string> names;
    for (const KindEntry& k : kinds)
        if (k.transforms) names.emplace_back(k.name);
    return listed(names);
}

std::string pinnable_transforms() {
    std::vector<std::string> names;
    for (const TransformEntry& t : transforms)
        if (t.param_count > 0) names.emplace_back(t.name);
    return listed(names);
}

}  // namespace ethos::kb
