// Internal to load_case_base (case_base.cpp), not part of the knowledge base's interface: what the
// file readers (case_base_json.cpp, case_base_csv.cpp) share with the builder that checks their
// rows into cases and fits the encoders (case_builder.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/knowledge/case_base.hpp"
#include "engine/knowledge/cell.hpp"

namespace ethos::kb::loading {

struct Row {
    std::uint32_t line = 0;
    std::vector<Cell> cells;   // aligned with Columns::names
};

// The columns the schema needs: the features in order, then the id, the label and the intention.
struct Columns {
    std::vector<std::string> names;
    std::size_t id = 0, label = 0, intention = 0;
    std::unordered_map<std::string, std::size_t> index;

    std::optional<std::size_t> find(const std::string& name) const {
        const auto it = index.find(name);
        if (it == index.end()) return std::nullopt;
        return it->second;
    }
};

// `path:line`, or `path:line:column` when the column is known: where messages point.
std::string at(const std::string& path, std::uint32_t line);
std::string at(const std::string& path, Pos pos);

Error field_error(const std::string& path, Pos pos, const std::string& field, const std::string& what);

// Turns rows into cases one at a time (so a large file is never held twice as cells), then fits
// the encoders on all of them.
class CaseBuilder {
public:
    CaseBuilder(const Schema& schema, const Columns& columns, const std::string& path, bool csv)
        : schema_(schema), columns_(columns), path_(path), csv_(csv), nf_(schema.features.size()),
          text_column_(nf_, false) {}

    std::optional<Error> add(Row& row);
    // The case base, or an Error when it has no cases (pointing at `empty_line`) or an encoder
    // cannot be fitted.
    Result<CaseBase> finish(std::uint32_t empty_line);

private:
    Error error(Pos line, const std::string& field, const std::string& what) const {
        return field_error(path_, line, field, what);
    }

    std::optional<Error> feature(std::size_t f, Cell& c, Pos line, Value& v);
    std::optional<Error> id(const Cell& c, Pos line, std::int64_t& out);
    std::optional<Error> label(const Cell& c, Pos line, int& out) const;
    std::optional<Error> intention(Cell& c, Pos line, std::string& out) const;
    std::optional<Error> in_domain(const std::vector<std::string>& domain, const Value& v, Pos line, const std::string& field) const;
    std::vector<Value> categories(const CaseBase& base, std::size_t f) const;
    Result<Encoder> fit(const CaseBase& base, std::size_t f) const;

    const Schema& schema_;
    const Columns& columns_;
    const std::string& path_;
    bool csv_;
    std::size_t nf_;
    std::vector<bool> text_column_;
    std::vector<Case> cases_;
    std::unordered_map<std::int64_t, std::uint32_t> id_lines_;
};

// The file's text (not blank) read into a case base.
Result<CaseBase> read_json(std::string_view text, const std::string& path, const Schema& schema,
                           const Columns& columns);
Result<CaseBase> read_csv(std::string_view text, const std::string& path, const Schema& schema,
                          const Columns& columns);

}  // namespace ethos::kb::loading
