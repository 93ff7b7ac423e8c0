#include "engine/checker/types.hpp"

namespace ethos::check {

TypeTable::TypeTable() {
    for (TypeKind k : {TypeKind::error, TypeKind::unit, TypeKind::number, TypeKind::integer, TypeKind::boolean,
                       TypeKind::string, TypeKind::none, TypeKind::behaviour, TypeKind::dist, TypeKind::bin,
                       TypeKind::continuous, TypeKind::threshold})
        types_.push_back({k, 0, 0});
}

TypeId TypeTable::intern(TypeInfo info) {
    for (TypeId i = 0; i < types_.size(); ++i)
        if (types_[i] == info) return i;
    types_.push_back(info);
    return static_cast<TypeId>(types_.size() - 1);
}

TypeId TypeTable::optional(TypeId element) {
    if (is_optional(element) || kind(element) == TypeKind::error) return element;
    return intern({TypeKind::optional, 0, element});
}

bool TypeTable::assignable(TypeId from, TypeId to) const {
    if (from == to || kind(from) == TypeKind::error || kind(to) == TypeKind::error) return true;
    if (kind(from) == TypeKind::integer && kind(to) == TypeKind::number) return true;
    if (is_optional(to)) {
        if (kind(from) == TypeKind::none) return true;
        return assignable(strip_optional(from), info(to).element);
    }
    if (kind(from) == TypeKind::list && kind(to) == TypeKind::list) {
        const TypeId fe = info(from).element, te = info(to).element;
        return fe == te || kind(fe) == TypeKind::error || (kind(fe) == TypeKind::none);  // [] fits any list
    }
    return false;
}

TypeId TypeTable::join(TypeId a, TypeId b) {
    if (a == b) return a;
    if (kind(a) == TypeKind::error) return b;
    if (kind(b) == TypeKind::error) return a;
    if (is_numeric(a) && is_numeric(b)) return number();
    if (kind(a) == TypeKind::none) return optional(b);
    if (kind(b) == TypeKind::none) return optional(a);
    if (is_optional(a) || is_optional(b)) {
        const TypeId inner = join(strip_optional(a), strip_optional(b));
        return kind(inner) == TypeKind::error ? error() : optional(inner);
    }
    if (kind(a) == TypeKind::list && kind(b) == TypeKind::list) {
        if (kind(info(a).element) == TypeKind::none) return b;
        if (kind(info(b).element) == TypeKind::none) return a;
    }
    return error();
}

}  // namespace ethos::check
