// The checker's types, interned in a table so that a type is a small integer and equality is ==.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ethos::check {

using TypeId = std::uint32_t;

enum class TypeKind {
    error,       // a type error was already reported; never reported again
    unit,        // the value of a statement call
    number,
    integer,
    boolean,
    string,
    none,        // the type of the literal `none`
    behaviour,
    dist,        // a binned distribution
    bin,         // one bin of a distribution
    continuous,  // a continuous distribution, before `discretise`
    threshold,   // a character's threshold, seen by an evaluator: only compared, never computed with
    enumeration, // ref: enum index
    record,      // ref: record index
    agent,       // ref: agent index
    list,        // element
    optional,    // element
};

struct TypeInfo {
    TypeKind kind = TypeKind::error;
    std::uint32_t ref = 0;      // enumeration / record / agent index
    TypeId element = 0;         // list / optional

    friend bool operator==(const TypeInfo&, const TypeInfo&) = default;
};

class TypeTable {
public:
    TypeTable();

    TypeId intern(TypeInfo info);
    const TypeInfo& info(TypeId t) const { return types_[t]; }
    TypeKind kind(TypeId t) const { return types_[t].kind; }

    TypeId error() const { return 0; }
    // The type of an expression that never yields a value (`fail(…)`): the error type itself, which
    // fits every type, joins to the other branch's and is never reported, as a bottom type must.
    TypeId never() const { return error(); }
    TypeId unit() const { return 1; }
    TypeId number() const { return 2; }
    TypeId integer() const { return 3; }
    TypeId boolean() const { return 4; }
    TypeId string() const { return 5; }
    TypeId none() const { return 6; }
    TypeId behaviour() const { return 7; }
    TypeId dist() const { return 8; }
    TypeId bin() const { return 9; }
    TypeId continuous() const { return 10; }
    TypeId threshold() const { return 11; }
    TypeId list(TypeId element) { return intern({TypeKind::list, 0, element}); }
    TypeId optional(TypeId element);  // T?? is T?
    TypeId enumeration(std::uint32_t index) { return intern({TypeKind::enumeration, index, 0}); }
    TypeId record(std::uint32_t index) { return intern({TypeKind::record, index, 0}); }
    TypeId agent(std::uint32_t index) { return intern({TypeKind::agent, index, 0}); }

    bool is_numeric(TypeId t) const { return kind(t) == TypeKind::number || kind(t) == TypeKind::integer; }
    bool is_optional(TypeId t) const { return kind(t) == TypeKind::optional; }
    TypeId strip_optional(TypeId t) const { return is_optional(t) ? info(t).element : t; }

    // Can a value of `from` be used where `to` is expected? (int widens to number; T and none to T?)
    bool assignable(TypeId from, TypeId to) const;
    // The common type of two branches, or error() when there is none.
    TypeId join(TypeId a, TypeId b);

private:
    std::vector<TypeInfo> types_;
};

}  // namespace ethos::check
