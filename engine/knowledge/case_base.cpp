// Loading a case base: check the schema's columns, read the file (JSON or CSV: case_base_json.cpp,
// case_base_csv.cpp) into rows of cells, check every cell against its column, then fit the
// encoders once (case_builder.cpp; SPEC §7.1–7.3).
#include "engine/knowledge/case_base.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/knowledge/case_base_impl.hpp"
#include "grammar/digest.hpp"
#include "grammar/read_file.hpp"

namespace ethos::kb {
namespace fs = std::filesystem;

namespace {

using loading::Columns;

constexpr std::size_t max_file_bytes = 64u << 20;

// The columns the schema needs, once the schema is found coherent (a name for each column, none
// twice, a partition feature that exists, k at least 1, pins only where they mean something).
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
        return Error{fmt::format("{}: the case base file is empty", loading::at(path, Pos{1, 1}))};
    }
    auto out = ext == ".csv" ? loading::read_csv(text, path, schema, columns.value())
                             : loading::read_json(text, path, schema, columns.value());
    if (out) out.value().digest = sha256_hex(text);
    return out;
}

}  // namespace ethos::kb
