// Source files and positions. Every later stage refers to text through a Range, so any of
// them can point a person at `file:line:col` and show the line.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ethos {

// A byte range [begin, end) inside one source file, identified by its index in a SourceSet.
struct Range {
    std::uint32_t file = 0;
    std::uint32_t begin = 0;
    std::uint32_t end = 0;

    friend bool operator==(const Range&, const Range&) = default;
};

struct LineCol {
    std::uint32_t line = 1;    // 1-based
    std::uint32_t column = 1;  // 1-based, counted in Unicode code points
};

class SourceFile {
public:
    SourceFile(std::string path, std::string text);

    const std::string& path() const { return path_; }
    std::string_view text() const { return text_; }
    LineCol line_col(std::uint32_t offset) const;
    std::string_view line_text(std::uint32_t line) const;  // without the line break

private:
    std::string_view trimmed(std::uint32_t begin, std::uint32_t end) const;
    std::string path_;
    std::string text_;
    std::vector<std::uint32_t> line_starts_;
    // The number of characters (UTF-8 lead bytes) before each 64-byte block, so that a column is
    // counted from the nearest block, not from the start of a line that may be megabytes long.
    std::vector<std::uint32_t> chars_before_block_;
    std::uint32_t chars_before(std::uint32_t offset) const;
};

// Owns every file of one run; ranges index into it. Files are never removed.
class SourceSet {
public:
    std::uint32_t add(std::string path, std::string text);
    const SourceFile& file(std::uint32_t index) const { return *files_.at(index); }
    std::size_t size() const { return files_.size(); }
    std::string_view slice(Range r) const { return file(r.file).text().substr(r.begin, r.end - r.begin); }
    // `path:line:column` of the start of `r`.
    std::string position(Range r) const;

private:
    std::vector<std::unique_ptr<SourceFile>> files_;
};

}  // namespace ethos
