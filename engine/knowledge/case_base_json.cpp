// Reading a JSON case base: an array of flat objects, each handed to the builder as soon as it is
// complete, with every message pointing at the line and column of what it is about.
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

#include "engine/compat/python.hpp"
#include "engine/knowledge/case_base_impl.hpp"

namespace ethos::kb::loading {

namespace {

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

// Reads a JSON case base from SAX events, an array of flat objects, handing each object to the
// builder as soon as it is complete.
class JsonRows final : public nlohmann::json_sax<nlohmann::json> {
public:
    JsonRows(std::string_view text, const std::string& path, const Schema& schema, const Columns& columns,
             bool pandas_floats, CaseBuilder& builder)
        : text_(text), path_(path), schema_(schema), columns_(columns), pandas_floats_(pandas_floats), builder_(builder),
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
        // A set-valued feature's cell: its strings are gathered, then handed over as the array's text.
        if (depth_ == 2 && column_ < schema_.features.size() && entry(schema_.features[column_].kind).coding == Coding::set) {
            set_items_ = nlohmann::json::array();
            depth_ = 3;
            return true;
        }
        return value(Cell{Cell::Tag::array, 0, 0, 0.0, {}, {}}, true);
    }

    bool end_array() override {
        if (depth_ == 3) {
            depth_ = 2;
            return value(Cell{Cell::Tag::array, 0, 0, 0.0, set_items_.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), {}});
        }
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
        if (depth_ == 3) {   // an element of a set-valued cell
            if (cell.tag == Cell::Tag::text && !nested) {
                set_items_.push_back(std::move(cell.text));
                return true;
            }
            return fail(field_error(path_, value_pos_, columns_.names[column_],
                                    fmt::format("element {} of the set is not a string: {}", set_items_.size() + 1, spelled(cell))));
        }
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
    const Schema& schema_;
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
    nlohmann::json set_items_;   // the strings of the set-valued cell being read (depth 3)
};

}  // namespace

Result<CaseBase> read_json(std::string_view text, const std::string& path, const Schema& schema,
                           const Columns& columns) {
    CaseBuilder builder(schema, columns, path, false);
    JsonRows sax(text, path, schema, columns, schema.pandas_json_floats, builder);
    const bool ok = nlohmann::json::sax_parse(text, &sax);
    if (sax.error) return *sax.error;
    if (!ok) return Error{fmt::format("{}: invalid JSON", at(path, Pos{1, 1}))};
    return builder.finish(sax.array_line);
}

}  // namespace ethos::kb::loading
