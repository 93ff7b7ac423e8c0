// Checking the rows a reader hands over into cases, then fitting the encoders once (SPEC §7.1–7.3).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <system_error>

#include "engine/knowledge/case_base_impl.hpp"
#include "grammar/suggest.hpp"

namespace ethos::kb::loading {

std::string at(const std::string& path, std::uint32_t line) { return fmt::format("{}:{}", path, line); }
std::string at(const std::string& path, Pos pos) {
    return pos.column == 0 ? at(path, pos.line) : fmt::format("{}:{}:{}", path, pos.line, pos.column);
}

Error field_error(const std::string& path, Pos pos, const std::string& field, const std::string& what) {
    return Error{fmt::format("{}: field '{}': {}", at(path, pos), field, what)};
}

namespace {

// The category order: numbers ascending, then text in byte order (the null category is last).
bool category_less(const Value& a, const Value& b) {
    if (a.tag != b.tag) return a.tag == Value::Tag::number;
    if (a.tag == Value::Tag::number) return a.number < b.number;
    return a.text < b.text;
}

bool same_value(const Value& a, const Value& b) {
    if (a.tag != b.tag) return false;
    if (a.tag == Value::Tag::number) return a.number == b.number;
    return a.text == b.text;
}

}  // namespace

std::optional<Error> CaseBuilder::add(Row& row) {
    if (cases_.size() == max_cases) {
        return Error{fmt::format("{}: the case base has more than {} cases", at(path_, row.line), max_cases)};
    }
    Case kase;
    kase.line = row.line;
    kase.features.resize(nf_);
    // A cell's own position when the reader knows it, else its row's line.
    auto pos = [&](const Cell& c) { return c.pos.line != 0 ? c.pos : Pos{row.line, 0}; };
    for (std::size_t f = 0; f < nf_; ++f) {
        if (auto e = feature(f, row.cells[f], pos(row.cells[f]), kase.features[f])) return e;
    }
    if (auto e = id(row.cells[columns_.id], pos(row.cells[columns_.id]), kase.id)) return e;
    if (auto e = label(row.cells[columns_.label], pos(row.cells[columns_.label]), kase.label)) return e;
    if (auto e = intention(row.cells[columns_.intention], pos(row.cells[columns_.intention]), kase.intention)) return e;
    cases_.push_back(std::move(kase));
    return std::nullopt;
}

Result<CaseBase> CaseBuilder::finish(std::uint32_t empty_line) {
    if (cases_.empty()) return Error{fmt::format("{}: the case base has no cases", at(path_, empty_line))};
    // A CSV column coded by categories is numbers when every non-empty cell is one; text columns
    // keep null as the category `None` (as pandas and sklearn's OrdinalEncoder do, last in order).
    for (std::size_t f = 0; f < nf_; ++f) {
        if (entry(schema_.features[f].kind).coding != Coding::categories) continue;
        if (csv_ && !text_column_[f]) {
            for (Case& k : cases_) {
                Value& v = k.features[f];
                if (v.tag != Value::Tag::text) continue;
                double x = 0.0;
                (void)parse_double(v.text, x);
                v = Value::of(x);
            }
        }
        if (text_column_[f]) {
            for (Case& k : cases_) {
                if (k.features[f].tag == Value::Tag::missing) k.features[f] = Value::of(std::string(null_category));
            }
        }
    }
    CaseBase base;
    base.schema = schema_;
    base.path = path_;
    base.cases = std::move(cases_);
    base.encoders.resize(nf_);
    base.categories.resize(nf_);
    for (std::size_t f = 0; f < nf_; ++f) {
        const Coding coding = entry(schema_.features[f].kind).coding;
        if (coding == Coding::categories) {
            base.categories[f] = categories(base, f);
        } else if (coding == Coding::transform) {
            auto e = fit(base, f);
            if (!e) return e.error();
            base.encoders[f] = e.value();
        }
    }
    return base;
}

std::optional<Error> CaseBuilder::feature(std::size_t f, Cell& c, Pos line, Value& v) {
    const Feature& feature = schema_.features[f];
    // An array only reaches a set-valued feature (the JSON reader refuses it elsewhere), as its text.
    const bool set_cell = c.tag == Cell::Tag::array && entry(feature.kind).coding == Coding::set;
    const bool nested = (c.tag == Cell::Tag::array || c.tag == Cell::Tag::object) && !set_cell;
    if (nested) return error(line, feature.name, "expected a number, a string or null, not " + spelled(c));
    auto read = entry(feature.kind).read(c);
    if (!read) return error(line, feature.name, read.error().message);
    v = std::move(read.value().value);
    if (read.value().text) text_column_[f] = true;
    if (feature.domain && v.tag != Value::Tag::missing) return in_domain(*feature.domain, v, line, feature.name);
    return std::nullopt;
}

// A categorical value no query can give would never be matched: the case would silently never be
// retrieved, a typo changing decisions. Refused where it is written, with the nearest value.
std::optional<Error> CaseBuilder::in_domain(const std::vector<std::string>& domain, const Value& v, Pos line,
                                            const std::string& field) const {
    if (v.tag == Value::Tag::text && std::find(domain.begin(), domain.end(), v.text) != domain.end()) return std::nullopt;
    const std::string given = v.tag == Value::Tag::text ? fmt::format("`{}`", v.text) : fmt::format("the number {}", v.number);
    const std::string hint = v.tag == Value::Tag::text ? did_you_mean(v.text, domain) : "";
    return error(line, field, fmt::format("{} is not a value the query can give{}; it gives one of {}", given,
                                          hint.empty() ? "" : " (" + hint + ")", fmt::join(domain, ", ")));
}

namespace {

// A cell written as an integer: a JSON integer, or CSV text that is one whole. `1.0` is not one:
// an id or a label is written as an integer, and a float that happens to be whole is more likely
// a column of numbers given there by mistake. Both the id and the label are read by it.
std::optional<std::int64_t> integer_cell(const Cell& c) {
    if (c.tag == Cell::Tag::integer) return c.integer;
    if (c.tag != Cell::Tag::raw) return std::nullopt;
    std::int64_t i = 0;
    const auto [ptr, ec] = std::from_chars(c.text.data(), c.text.data() + c.text.size(), i);
    if (ec == std::errc{} && ptr == c.text.data() + c.text.size()) return i;
    return std::nullopt;
}

// Whether the cell is an integer literal that 64 bits cannot hold.
bool out_of_range(const Cell& c) {
    if (c.tag == Cell::Tag::unsigned_integer) return true;
    if (c.tag != Cell::Tag::raw && !(c.tag == Cell::Tag::number && !c.text.empty())) return false;
    std::string_view digits = c.text;
    if (digits.starts_with('-')) digits.remove_prefix(1);
    return !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
}

}  // namespace

std::optional<Error> CaseBuilder::id(const Cell& c, Pos line, std::int64_t& out) {
    const std::string& name = schema_.id_column;
    if (c.tag == Cell::Tag::null || c.tag == Cell::Tag::absent) return error(line, name, "the case id is missing");
    const std::optional<std::int64_t> value = integer_cell(c);
    if (!value && out_of_range(c))
        return error(line, name, fmt::format("the case id {} is outside the 64-bit range of an integer ({} to {})", spelled(c), INT64_MIN, INT64_MAX));
    if (!value) return error(line, name, "the case id must be an integer, not " + spelled(c));
    const auto [it, fresh] = id_lines_.emplace(*value, line.line);
    if (!fresh) return error(line, name, fmt::format("duplicate case id {} (first on line {})", *value, it->second));
    out = *value;
    return std::nullopt;
}

std::optional<Error> CaseBuilder::label(const Cell& c, Pos line, int& out) const {
    const std::optional<std::int64_t> x = integer_cell(c);
    if (!x || (*x != 0 && *x != 1)) {
        double y = 0.0;
        const bool whole = (c.tag == Cell::Tag::number && (c.number == 0.0 || c.number == 1.0)) ||
                           (c.tag == Cell::Tag::raw && parse_double(c.text, y) == Parsed::ok && (y == 0.0 || y == 1.0));
        if (whole)
            return error(line, schema_.label_column,
                         "the label must be the integer 0 or 1, not " + spelled(c) + ": a label is written as an integer, as a case id is");
        return error(line, schema_.label_column, "the label must be 0 or 1, not " + spelled(c));
    }
    out = static_cast<int>(*x);
    return std::nullopt;
}

std::optional<Error> CaseBuilder::intention(Cell& c, Pos line, std::string& out) const {
    const std::string& name = schema_.intention_column;
    const bool textual = c.tag == Cell::Tag::text || c.tag == Cell::Tag::raw;
    if (c.tag == Cell::Tag::null || c.tag == Cell::Tag::absent || (textual && c.text.empty())) {
        return error(line, name, "the intention is empty");
    }
    if (!textual) return error(line, name, "the intention must be text, not " + spelled(c));
    const auto& allowed = schema_.intentions;
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), c.text) == allowed.end())
        return error(line, name, fmt::format("the intention `{}` is not a value of the governor; it must be one of {}", c.text,
                                             fmt::join(allowed, ", ")));
    out = std::move(c.text);
    return std::nullopt;
}

std::vector<Value> CaseBuilder::categories(const CaseBase& base, std::size_t f) const {
    std::vector<Value> values;
    bool has_null = false;
    for (const Case& k : base.cases) {
        const Value& v = k.features[f];
        if (v.tag == Value::Tag::missing) continue;
        if (text_column_[f] && v.tag == Value::Tag::text && v.text == null_category) {
            has_null = true;
            continue;
        }
        values.push_back(v);
    }
    std::sort(values.begin(), values.end(), category_less);
    values.erase(std::unique(values.begin(), values.end(), same_value), values.end());
    if (has_null) values.push_back(Value::of(std::string(null_category)));
    return values;
}

Result<Encoder> CaseBuilder::fit(const CaseBase& base, std::size_t f) const {
    const Feature& feature = schema_.features[f];
    const TransformEntry& t = entry(feature.transform);
    if (t.param_count == 0) return t.pin({});
    if (feature.pinned) return t.pin(*feature.pinned);
    std::vector<double> present, column(base.cases.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < base.cases.size(); ++i) {
        const Value& v = base.cases[i].features[f];
        if (v.tag != Value::Tag::number) continue;
        present.push_back(v.number);
        column[i] = v.number;
    }
    if (present.empty()) {
        return Error{fmt::format("{}: field '{}': every value is missing, so the {} transform cannot be fitted",
                                 path_, feature.name, t.name)};
    }
    auto fitted = t.fit(present, column);
    if (!fitted) return Error{fmt::format("{}: field '{}': {}", path_, feature.name, fitted.error().message)};
    return fitted;
}

}  // namespace ethos::kb::loading
