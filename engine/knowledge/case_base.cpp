// Loading a case base: read the file (JSON or CSV) into rows of cells, check every cell against
// its column, then fit the encoders once (SPEC §7.1–7.3).
#include "engine/knowledge/case_base.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "engine/compat/python.hpp"
#include "engine/knowledge/cell.hpp"
#include "grammar/digest.hpp"
#include "grammar/read_file.hpp"
#include "grammar/utf8.hpp"

namespace ethos::kb {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t max_file_bytes = 64u << 20;

// ---------------------------------------------------------------------------------------------
// Cells and rows, as read from the file
// ---------------------------------------------------------------------------------------------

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

std::string at(const std::string& path, std::uint32_t line) { return fmt::format("{}:{}", path, line); }
std::string at(const std::string& path, Pos pos) {
    return pos.column == 0 ? at(path, pos.line) : fmt::format("{}:{}:{}", path, pos.line, pos.column);
}

Error field_error(const std::string& path, Pos pos, const std::string& field, const std::string& what) {
    return Error{fmt::format("{}: field '{}': {}", at(path, pos), field, what)};
}

// ---------------------------------------------------------------------------------------------
// JSON
// ---------------------------------------------------------------------------------------------

// Where each element of the top-level array starts. A tolerant scan of the text; the SAX parse
// reports syntax errors itself.
std::vector<Pos> element_starts(std::string_view text) {
    std::vector<Pos> starts;
    std::uint32_t line = 1;
    std::size_t line_start = 0;
    int depth = 0;
    bool in_string = false, escape = false, expect = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char ch = text[i];
        if (ch == '\n') {
            ++line;
            line_start = i + 1;
        }
        if (in_string) {
            if (escape) {
                escape = false;
            } else if (ch == '\\') {
                escape = true;
            } else if (ch == '"') {
                in_string = false;
            }
            continue;
        }
        if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n') continue;
        if (depth == 1 && expect && ch != ']') {
            starts.push_back(Pos{line, static_cast<std::uint32_t>(i - line_start + 1)});
            expect = false;
        }
        switch (ch) {
        case '"':
            in_string = true;
            break;
        case '[':
            ++depth;
            if (depth == 1) expect = true;
            break;
        case '{':
            ++depth;
            break;
        case ']':
        case '}':
            --depth;
            break;
        case ',':
            if (depth == 1) expect = true;
            break;
        default:
            break;
        }
    }
    return starts;
}

Pos pos_of_offset(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    const std::string_view before = text.substr(0, offset);
    const auto line = static_cast<std::uint32_t>(1 + std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start = before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1;
    return Pos{line, static_cast<std::uint32_t>(offset - line_start + 1)};
}

Pos first_token(std::string_view text) {
    const auto pos = text.find_first_not_of(" \t\r\n");
    return pos_of_offset(text, pos == std::string_view::npos ? text.size() : pos);
}

// ---------------------------------------------------------------------------------------------
// The schema's columns
// ---------------------------------------------------------------------------------------------

Result<Columns> columns_of(const Schema& schema, const std::string& path) {
    Columns columns;
    for (const Feature& f : schema.features) columns.names.push_back(f.name);
    columns.id = columns.names.size();
    columns.names.push_back(schema.id_column);
    columns.label = columns.names.size();
    columns.names.push_back(schema.label_column);
    columns.intention = columns.names.size();
    columns.names.push_back(schema.intention_column);
    for (std::size_t c = 0; c < columns.names.size(); ++c) {
        const std::string& name = columns.names[c];
        if (name.empty()) return Error{fmt::format("{}: the schema has a column without a name", path)};
        if (!columns.index.emplace(name, c).second) {
            return Error{fmt::format("{}: the schema names the column '{}' twice", path, name)};
        }
    }
    if (schema.partition && *schema.partition >= schema.features.size()) {
        return Error{fmt::format("{}: the schema's partition feature {} does not exist", path, *schema.partition)};
    }
    if (schema.k == 0) return Error{fmt::format("{}: the schema's k must be at least 1", path)};
    for (const Feature& f : schema.features) {
        if (!f.pinned) continue;
        const TransformEntry& t = entry(f.transform);
        if (!entry(f.kind).transforms || t.param_count == 0) {
            return Error{fmt::format("{}: feature '{}': only {} transforms can be pinned", path, f.name, pinnable_transforms())};
        }
        const auto& p = *f.pinned;
        if (!std::all_of(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(t.param_count), [](double x) { return std::isfinite(x); }))
            return Error{fmt::format("{}: feature '{}': a pinned parameter is not finite", path, f.name)};
        if (const std::string_view problem = t.check_pinned(p); !problem.empty())
            return Error{fmt::format("{}: feature '{}': {}", path, f.name, problem)};
    }
    return columns;
}

// ---------------------------------------------------------------------------------------------
// Checking rows into cases, then fitting the encoders
// ---------------------------------------------------------------------------------------------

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

constexpr const char* null_category = "None";

// Turns rows into cases one at a time (so a large file is never held twice as cells), then fits
// the encoders on all of them.
class CaseBuilder {
public:
    CaseBuilder(const Schema& schema, const Columns& columns, const std::string& path, bool csv)
        : schema_(schema), columns_(columns), path_(path), csv_(csv), nf_(schema.features.size()),
          text_column_(nf_, false) {}

    std::optional<Error> add(Row& row) {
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

    Result<CaseBase> finish(std::uint32_t empty_line) {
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

private:
    Error error(Pos line, const std::string& field, const std::string& what) const {
        return field_error(path_, line, field, what);
    }

    std::optional<Error> feature(std::size_t f, Cell& c, Pos line, Value& v) {
        const Feature& feature = schema_.features[f];
        const bool nested = c.tag == Cell::Tag::array || c.tag == Cell::Tag::object;
        if (nested) return error(line, feature.name, "expected a number, a string or null, not " + spelled(c));
        auto read = entry(feature.kind).read(c);
        if (!read) return error(line, feature.name, read.error().message);
        v = std::move(read.value().value);
        if (read.value().text) text_column_[f] = true;
        return std::nullopt;
    }

    std::optional<Error> id(const Cell& c, Pos line, std::int64_t& out) {
        const std::string& name = schema_.id_column;
        if (c.tag == Cell::Tag::null || c.tag == Cell::Tag::absent) return error(line, name, "the case id is missing");
        std::optional<std::int64_t> value;
        if (c.tag == Cell::Tag::integer) {
            value = c.integer;
        } else if (c.tag == Cell::Tag::raw) {
            std::int64_t i = 0;
            const auto [ptr, ec] = std::from_chars(c.text.data(), c.text.data() + c.text.size(), i);
            if (ec == std::errc{} && ptr == c.text.data() + c.text.size()) value = i;
        }
        // `1.0` is refused too: an id is written as an integer, and a float that happens to be whole
        // is more likely a column of numbers given as the id by mistake.
        if (!value) return error(line, name, "the case id must be an integer, not " + spelled(c));
        const auto [it, fresh] = id_lines_.emplace(*value, line.line);
        if (!fresh) return error(line, name, fmt::format("duplicate case id {} (first on line {})", *value, it->second));
        out = *value;
        return std::nullopt;
    }

    std::optional<Error> label(const Cell& c, Pos line, int& out) const {
        std::optional<double> x;
        if (c.tag == Cell::Tag::integer) {
            x = static_cast<double>(c.integer);
        } else if (c.tag == Cell::Tag::number) {
            x = c.number;
        } else if (c.tag == Cell::Tag::raw) {
            double y = 0.0;
            if (parse_double(c.text, y) == Parsed::ok) x = y;
        }
        if (!x || (*x != 0.0 && *x != 1.0)) {
            return error(line, schema_.label_column, "the label must be 0 or 1, not " + spelled(c));
        }
        out = *x == 1.0 ? 1 : 0;
        return std::nullopt;
    }

    std::optional<Error> intention(Cell& c, Pos line, std::string& out) const {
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

    std::vector<Value> categories(const CaseBase& base, std::size_t f) const {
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

    Result<Encoder> fit(const CaseBase& base, std::size_t f) const {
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

    const Schema& schema_;
    const Columns& columns_;
    const std::string& path_;
    bool csv_;
    std::size_t nf_;
    std::vector<bool> text_column_;
    std::vector<Case> cases_;
    std::unordered_map<std::int64_t, std::uint32_t> id_lines_;
};

// ---------------------------------------------------------------------------------------------
// JSON
// ---------------------------------------------------------------------------------------------

// Reads a JSON case base from SAX events, an array of flat objects, handing each object to the
// builder as soon as it is complete.
class JsonRows final : public nlohmann::json_sax<nlohmann::json> {
public:
    JsonRows(std::string_view text, const std::string& path, const Columns& columns, bool pandas_floats,
             CaseBuilder& builder)
        : text_(text), path_(path), columns_(columns), pandas_floats_(pandas_floats), builder_(builder),
          starts_(element_starts(text)) {}

    std::optional<Error> error;
    std::uint32_t array_line = 1;

    bool null() override { return value(Cell{Cell::Tag::null, 0, 0, 0.0, {}, {}}); }
    bool boolean(bool v) override { return value(Cell{Cell::Tag::boolean, 0, 0, v ? 1.0 : 0.0, {}, {}}); }
    bool number_integer(number_integer_t v) override {
        return value(Cell{Cell::Tag::integer, v, 0, 0.0, std::to_string(v), {}});
    }
    bool number_unsigned(number_unsigned_t v) override {
        if (v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
            return value(Cell{Cell::Tag::integer, static_cast<std::int64_t>(v), 0, 0.0, std::to_string(v), {}});
        }
        return value(Cell{Cell::Tag::unsigned_integer, 0, v, 0.0, std::to_string(v), {}});
    }
    bool number_float(number_float_t v, const string_t& literal) override {
        double x = v;
        if (pandas_floats_) {
            if (const auto quirk = compat::python::pandas_imprecise_double(literal)) x = *quirk;
        }
        return value(Cell{Cell::Tag::number, 0, 0, x, literal, {}});
    }
    bool string(string_t& v) override { return value(Cell{Cell::Tag::text, 0, 0, 0.0, v, {}}); }
    bool binary(binary_t&) override { return value(Cell{Cell::Tag::array, 0, 0, 0.0, {}, {}}, true); }

    bool start_object(std::size_t) override {
        if (depth_ == 0) return not_an_array();
        if (depth_ == 1) {
            row_.line = element_line();
            object_pos_ = next_object();
            row_.cells.assign(columns_.names.size(), Cell{});
            depth_ = 2;
            return true;
        }
        return value(Cell{Cell::Tag::object, 0, 0, 0.0, {}, {}}, true);
    }

    bool key(string_t& k) override {
        const Pos key_pos = next_key();
        const auto column = columns_.find(k);
        if (!column) return fail(field_error(path_, key_pos, k, "the column is not declared by the schema"));
        if (row_.cells[*column].tag != Cell::Tag::absent) {
            return fail(field_error(path_, key_pos, k, "the column appears twice"));
        }
        column_ = *column;
        return true;
    }

    bool end_object() override {
        depth_ = 1;
        ++elements_;
        for (std::size_t c = 0; c < columns_.names.size(); ++c) {
            if (row_.cells[c].tag == Cell::Tag::absent) {
                return fail(field_error(path_, object_pos_, columns_.names[c], "the column is missing"));
            }
        }
        if (auto e = builder_.add(row_)) return fail(std::move(*e));
        return true;
    }

    bool start_array(std::size_t) override {
        if (depth_ == 0) {
            array_line = first_token(text_).line;
            depth_ = 1;
            return true;
        }
        return value(Cell{Cell::Tag::array, 0, 0, 0.0, {}, {}}, true);
    }

    bool end_array() override {
        depth_ = 0;
        return true;
    }

    bool parse_error(std::size_t position, const std::string& last_token,
                     const nlohmann::detail::exception& ex) override {
        const std::size_t offending = position == 0 ? 0 : position - 1;
        // A number too large for a double (nlohmann's out_of_range.406) is a value that is not finite.
        if (ex.id == 406 && depth_ == 2) {
            error = field_error(path_, value_pos_, columns_.names[column_], "the value is not finite: " + last_token);
            return false;
        }
        // nlohmann's message is "[json.exception.parse_error.101] parse error at line L, column C: what".
        std::string what = ex.what();
        const auto column = what.find("column ");
        if (column != std::string::npos) {
            const auto colon = what.find(": ", column);
            if (colon != std::string::npos) what = what.substr(colon + 2);
        } else if (const auto bracket = what.find("] "); bracket != std::string::npos) {
            what = what.substr(bracket + 2);
        }
        error = Error{fmt::format("{}: invalid JSON: {}", at(path_, pos_of_offset(text_, offending)), what)};
        return false;
    }

private:
    // Positions for messages, from a scan of the text that runs alongside the SAX parse: the SAX
    // reports objects and keys in document order, so each call finds the next one after the last.
    // The scan only moves forward (the whole file is scanned once) and skips strings.
    static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

    std::size_t skip_string(std::size_t i) const {  // i at the opening quote → after the closing one
        for (++i; i < text_.size() && text_[i] != '"';) i += text_[i] == '\\' ? 2 : 1;
        return i + 1;
    }

    Pos walk_to(std::size_t to) {
        to = std::min(to, text_.size());
        for (; scan_ < to; ++scan_)
            if (text_[scan_] == '\n') {
                ++scan_line_;
                line_start_ = scan_ + 1;
            }
        return Pos{scan_line_, static_cast<std::uint32_t>(scan_ - line_start_ + 1)};
    }

    Pos next_object() {
        for (std::size_t i = scan_; i < text_.size();) {
            if (text_[i] == '"') {
                i = skip_string(i);
            } else if (text_[i] == '{') {
                return walk_to(i);
            } else {
                ++i;
            }
        }
        return Pos{row_.line, 0};
    }

    // The next key's position; value_pos_ becomes where its value starts.
    Pos next_key() {
        for (std::size_t i = scan_; i < text_.size();) {
            if (text_[i] != '"') {
                ++i;
                continue;
            }
            const std::size_t start = i;
            i = skip_string(i);
            std::size_t j = i;
            while (j < text_.size() && blank(text_[j])) ++j;
            if (j >= text_.size() || text_[j] != ':') continue;
            for (++j; j < text_.size() && blank(text_[j]);) ++j;
            const Pos key = walk_to(start);
            value_pos_ = walk_to(j);
            return key;
        }
        value_pos_ = Pos{row_.line, 0};
        return value_pos_;
    }

    Pos element_pos() const { return elements_ < starts_.size() ? starts_[elements_] : first_token(text_); }
    std::uint32_t element_line() const { return element_pos().line; }

    bool fail(Error e) {
        error = std::move(e);
        return false;
    }

    bool not_an_array() {
        return fail(Error{
            fmt::format("{}: the case base must be a JSON array of objects", at(path_, first_token(text_)))});
    }

    // A scalar (or, when `nested`, an array or object) as a value.
    bool value(Cell cell, bool nested = false) {
        if (depth_ == 0) return not_an_array();
        if (depth_ == 1) {
            return fail(Error{fmt::format("{}: case {} of the array is not a JSON object", at(path_, element_pos()),
                                          elements_ + 1)});
        }
        if (nested) {
            return fail(field_error(path_, value_pos_, columns_.names[column_],
                                    "expected a number, a string or null, not " + spelled(cell)));
        }
        cell.pos = value_pos_;
        row_.cells[column_] = std::move(cell);
        return true;
    }

    std::string_view text_;
    const std::string& path_;
    const Columns& columns_;
    bool pandas_floats_;
    CaseBuilder& builder_;
    std::vector<Pos> starts_;
    Row row_;
    int depth_ = 0;
    std::size_t column_ = 0;
    std::size_t elements_ = 0;
    std::size_t scan_ = 0, line_start_ = 0;   // the position scan
    std::uint32_t scan_line_ = 1;
    Pos object_pos_, value_pos_;
};

Result<CaseBase> read_json(std::string_view text, const std::string& path, const Schema& schema,
                           const Columns& columns) {
    CaseBuilder builder(schema, columns, path, false);
    JsonRows sax(text, path, columns, schema.pandas_json_floats, builder);
    const bool ok = nlohmann::json::sax_parse(text, &sax);
    if (sax.error) return *sax.error;
    if (!ok) return Error{fmt::format("{}: invalid JSON", at(path, Pos{1, 1}))};
    return builder.finish(sax.array_line);
}

// ---------------------------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------------------------

// RFC 4180 records, one at a time: fields separated by commas, records by LF or CRLF, quoted
// fields with "" for a quote (and possibly line breaks). Lines with nothing on them are skipped.
class CsvReader {
public:
    CsvReader(std::string_view text, const std::string& path) : text_(text), path_(path) {
        if (text_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;   // a UTF-8 byte order mark
    }

    // The next record into `fields` (at most `keep` of them are kept, with their positions;
    // `count` says how many there were, `end` where the record ends). False at the end of the text.
    Result<bool> next(std::vector<std::string>& fields, std::vector<Pos>& positions, std::size_t keep, std::size_t& count,
                      Pos& end) {
        const std::size_t n = text_.size();
        while (i_ < n && (text_[i_] == '\n' || (text_[i_] == '\r' && i_ + 1 < n && text_[i_ + 1] == '\n'))) {
            i_ += text_[i_] == '\r' ? 2 : 1;
            new_line();
        }
        if (i_ >= n) return false;
        fields.clear();
        positions.clear();
        count = 0;
        for (;;) {
            std::string field;
            const Pos start = here();
            if (text_[i_] == '"') {
                ++i_;
                for (;;) {
                    if (i_ >= n) return Error{fmt::format("{}: a quoted field is not closed", at(path_, start))};
                    const char c = text_[i_];
                    if (c == '"') {
                        if (i_ + 1 < n && text_[i_ + 1] == '"') {
                            field += '"';
                            i_ += 2;
                            continue;
                        }
                        ++i_;
                        break;
                    }
                    field += c;
                    ++i_;
                    if (c == '\n') new_line();
                }
                if (!at_end_of_line() && text_[i_] != ',') {
                    return Error{fmt::format("{}: unexpected text after the closing quote of a field", at(path_, here()))};
                }
            } else {
                while (!at_end_of_line() && text_[i_] != ',') {
                    if (text_[i_] == '"') {
                        return Error{fmt::format("{}: a quote inside an unquoted field (quote the whole field)",
                                                 at(path_, here()))};
                    }
                    field += text_[i_];
                    ++i_;
                }
            }
            if (count++ < keep) {
                fields.push_back(std::move(field));
                positions.push_back(start);
            }
            if (i_ < n && text_[i_] == ',') {
                ++i_;
                if (i_ >= n) {   // a trailing comma at the very end: one more, empty, field
                    end = here();
                    if (count++ < keep) {
                        fields.emplace_back();
                        positions.push_back(end);
                    }
                    return true;
                }
                continue;
            }
            end = here();
            if (i_ < n && text_[i_] == '\r') ++i_;
            if (i_ < n && text_[i_] == '\n') {
                ++i_;
                new_line();
            }
            return true;
        }
    }

private:
    Pos here() const { return Pos{line_, static_cast<std::uint32_t>(i_ - line_start_ + 1)}; }
    void new_line() {  // i_ is just past a line break
        ++line_;
        line_start_ = i_;
    }

    bool at_end_of_line() const {
        const std::size_t n = text_.size();
        return i_ >= n || text_[i_] == '\n' || (text_[i_] == '\r' && (i_ + 1 >= n || text_[i_ + 1] == '\n'));
    }

    std::string_view text_;
    const std::string& path_;
    std::size_t i_ = 0;
    std::size_t line_start_ = 0;
    std::uint32_t line_ = 1;
};

Result<CaseBase> read_csv(std::string_view text, const std::string& path, const Schema& schema,
                          const Columns& columns) {
    CsvReader reader(text, path);
    std::vector<std::string> header;
    std::vector<Pos> header_pos;
    std::size_t count = 0;
    Pos header_end;
    auto more = reader.next(header, header_pos, std::numeric_limits<std::size_t>::max(), count, header_end);
    if (!more) return more.error();
    if (!more.value()) return Error{fmt::format("{}: the case base file is empty", at(path, Pos{1, 1}))};
    // Header: each name once, each declared; then every column the schema needs.
    std::vector<std::optional<std::size_t>> position(columns.names.size());
    std::vector<std::size_t> of_field(header.size());
    for (std::size_t f = 0; f < header.size(); ++f) {
        const auto column = columns.find(header[f]);
        if (!column) return field_error(path, header_pos[f], header[f], "the column is not declared by the schema");
        if (position[*column]) return field_error(path, header_pos[f], header[f], "the column appears twice");
        position[*column] = f;
        of_field[f] = *column;
    }
    for (std::size_t c = 0; c < columns.names.size(); ++c) {
        if (!position[c]) return field_error(path, Pos{header_pos[0].line, 0}, columns.names[c], "the column is missing");
    }
    CaseBuilder builder(schema, columns, path, true);
    std::vector<std::string> fields;
    std::vector<Pos> positions;
    Row row;
    for (;;) {
        Pos end;
        // One more than the header, to point at the first field too many.
        more = reader.next(fields, positions, header.size() + 1, count, end);
        if (!more) return more.error();
        if (!more.value()) break;
        if (count != header.size()) {
            const Pos where = count > header.size() ? positions[header.size()] : end;
            return Error{fmt::format("{}: expected {} fields as in the header, found {}", at(path, where), header.size(),
                                     count)};
        }
        row.line = positions[0].line;
        row.cells.assign(columns.names.size(), Cell{});
        for (std::size_t f = 0; f < fields.size(); ++f)
            if (const auto bad = check_utf8(fields[f])) return field_error(path, positions[f], header[f], "the field has " + bad->what);
        for (std::size_t f = 0; f < fields.size(); ++f) {
            Cell& cell = row.cells[of_field[f]];
            cell.tag = fields[f].empty() ? Cell::Tag::null : Cell::Tag::raw;
            cell.text = std::move(fields[f]);
            cell.pos = positions[f];
        }
        if (auto e = builder.add(row)) return *e;
    }
    return builder.finish(header_pos[0].line);
}

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

Result<CaseBase> load_case_base(const std::string& path, const Schema& schema) {
    const std::string ext = lower_extension(path);
    if (ext != ".json" && ext != ".csv") {
        return Error{fmt::format("{}: cannot read the case base: the file name must end in .json or .csv", path)};
    }
    auto columns = columns_of(schema, path);
    if (!columns) return columns.error();

    auto read = read_file(path, max_file_bytes);
    if (!read) return Error{fmt::format("{}: cannot read the case base: {}", path, read.error().message)};
    const std::string text = std::move(read).value();
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
        return Error{fmt::format("{}: the case base file is empty", at(path, Pos{1, 1}))};
    }
    auto out = ext == ".csv" ? read_csv(text, path, schema, columns.value()) : read_json(text, path, schema, columns.value());
    if (out) out.value().digest = sha256_hex(text);
    return out;
}

}  // namespace ethos::kb
