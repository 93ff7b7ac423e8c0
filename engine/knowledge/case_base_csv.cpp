// Reading a CSV case base: a header line naming the columns, then one case a record.
#include <fmt/format.h>

#include <limits>

#include "engine/knowledge/case_base_impl.hpp"
#include "grammar/utf8.hpp"

namespace ethos::kb::loading {

namespace {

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

}  // namespace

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

}  // namespace ethos::kb::loading
