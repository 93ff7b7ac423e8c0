#include "render/table_data.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "render/atlas_csv.hpp"

namespace ethos::render {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* table_schema = "ethos-table/1";

std::string mark(const scenario::TableReport::Cell& c) {
    if (!c.fault.empty()) return "!";
    return c.id ? std::to_string(*c.id) : "?";
}

// Reads a table's JSON, keeping the first thing that is wrong (at its JSON path) and going on
// with empty values, which are then never used.
struct Reader {
    std::string error;

    void fail(const std::string& path, const std::string& expected) {
        if (error.empty()) error = fmt::format("{}: expected {}", path, expected);
    }
    const json* member(const json& object, const char* key, const std::string& path) {
        if (object.is_object() && object.contains(key)) return &object.at(key);
        fail(path, fmt::format("an object with `{}`", key));
        return nullptr;
    }
    std::string text(const json* j, const std::string& path) {
        if (j && j->is_string()) return j->get<std::string>();
        if (j) fail(path, "a string");
        return {};
    }
    const json& array(const json* j, const std::string& path) {
        static const json empty = json::array();   // immutable: the array of what is not one
        if (j && j->is_array()) return *j;
        if (j) fail(path, "an array");
        return empty;
    }
};

}  // namespace

std::string table_csv(const scenario::TableReport& r) {
    std::vector<std::string> header{"scenario", "description"};
    for (const std::string& c : r.characters) header.push_back(csv_field(c));
    std::string out = fmt::format("{}\n", fmt::join(header, ","));
    for (const scenario::TableReport::Row& row : r.rows) {
        std::vector<std::string> fields{csv_field(row.scenario), csv_field(row.description)};
        for (const scenario::TableReport::Cell& c : row.cells) fields.push_back(mark(c));
        out += fmt::format("{}\n", fmt::join(fields, ","));
    }
    return out;
}

ordered_json table_json(const scenario::TableReport& r) {
    ordered_json out;
    out["schema"] = table_schema;
    out["title"] = r.title;
    if (!r.policy.empty()) out["policy"] = r.policy;
    out["catalogue"] = r.catalogue;
    out["characters"] = r.characters;
    ordered_json rows = ordered_json::array();
    for (const scenario::TableReport::Row& row : r.rows) {
        ordered_json cells = ordered_json::array();
        for (std::size_t i = 0; i < row.cells.size() && i < r.characters.size(); ++i) {
            const scenario::TableReport::Cell& c = row.cells[i];
            ordered_json cell;
            cell["character"] = r.characters[i];
            cell["behaviour"] = c.id ? ordered_json(*c.id) : ordered_json(nullptr);
            if (!c.fault.empty()) cell["fault"] = c.fault;
            cell["timeline"] = c.timeline;
            cells.push_back(std::move(cell));
        }
        rows.push_back({{"scenario", row.scenario}, {"description", row.description}, {"cells", std::move(cells)}});
    }
    out["rows"] = std::move(rows);
    ordered_json legend = ordered_json::array();
    for (const auto& [id, doc] : r.legend) legend.push_back({{"id", id}, {"doc", doc}});
    out["legend"] = std::move(legend);
    return out;
}

Result<scenario::TableReport> read_table_json(std::string_view source_text, const std::string& source) {
    // nlohmann throws on a syntax error: turned into a value here, at its edge.
    json j;
    try {
        j = json::parse(source_text);
    } catch (const json::parse_error& e) {
        std::string what = e.what();   // "[json.exception.parse_error.101] parse error at line 1, column 1: …"
        if (const auto end = what.find("] "); what.starts_with("[json.exception") && end != std::string::npos) what.erase(0, end + 2);
        return Error{fmt::format("{}: not JSON: {}", source, what)};
    }
    Reader in;
    if (!j.is_object() || !j.contains("schema") || j["schema"] != table_schema)
        return Error{fmt::format("{}: schema: expected \"{}\" (what `ethos table --format json` writes)", source, table_schema)};
    scenario::TableReport r;
    r.title = in.text(in.member(j, "title", "title"), "title");
    r.catalogue = in.text(in.member(j, "catalogue", "catalogue"), "catalogue");
    if (j.contains("policy")) r.policy = in.text(&j["policy"], "policy");   // absent from tables written before it was kept
    const json& characters = in.array(in.member(j, "characters", "characters"), "characters");
    for (std::size_t i = 0; i < characters.size(); ++i) r.characters.push_back(in.text(&characters[i], fmt::format("characters[{}]", i)));
    const json& rows = in.array(in.member(j, "rows", "rows"), "rows");
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::string at = fmt::format("rows[{}]", i);
        scenario::TableReport::Row row;
        row.scenario = in.text(in.member(rows[i], "scenario", at), at + ".scenario");
        row.description = in.text(in.member(rows[i], "description", at), at + ".description");
        const json& cells = in.array(in.member(rows[i], "cells", at), at + ".cells");
        if (cells.size() != r.characters.size()) in.fail(at + ".cells", fmt::format("one cell per character ({})", r.characters.size()));
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const std::string cat = fmt::format("{}.cells[{}]", at, c);
            scenario::TableReport::Cell cell;
            if (const json* id = in.member(cells[c], "behaviour", cat)) {
                if (id->is_number_integer()) cell.id = id->get<std::int64_t>();
                else if (!id->is_null()) in.fail(cat + ".behaviour", "an integer or null");
            }
            if (cells[c].is_object() && cells[c].contains("fault")) cell.fault = in.text(&cells[c]["fault"], cat + ".fault");
            if (cells[c].is_object() && cells[c].contains("timeline")) cell.timeline = in.text(&cells[c]["timeline"], cat + ".timeline");
            row.cells.push_back(std::move(cell));
        }
        r.rows.push_back(std::move(row));
    }
    const json& legend = in.array(in.member(j, "legend", "legend"), "legend");
    for (std::size_t i = 0; i < legend.size(); ++i) {
        const std::string at = fmt::format("legend[{}]", i);
        const json* id = in.member(legend[i], "id", at);
        if (id && !id->is_number_integer()) in.fail(at + ".id", "an integer");
        r.legend.emplace_back(id && id->is_number_integer() ? id->get<std::int64_t>() : 0, in.text(in.member(legend[i], "doc", at), at + ".doc"));
    }
    if (!in.error.empty()) return Error{fmt::format("{}: {}", source, in.error)};
    return r;
}

}  // namespace ethos::render
