// Looking the registry up by name, and its names as messages list them. Nothing here names a
// kind or a transform: the entries are in feature_kinds.hpp.
#include "engine/knowledge/feature_kinds.hpp"

#include "engine/knowledge/named.hpp"

namespace ethos::kb {

std::optional<Kind> kind_named(std::string_view name) { return named(kinds, name, &KindEntry::kind); }

std::optional<Transform> transform_named(std::string_view name) {
    return named(transforms, name, &TransformEntry::transform);
}

std::vector<std::string> kind_names() { return names(kinds); }

std::vector<std::string> transform_names() { return names(transforms); }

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
