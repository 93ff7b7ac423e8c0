#include "grammar/source.hpp"

#include <algorithm>

namespace ethos {

namespace {

constexpr std::uint32_t block = 64;

// A column counts characters: UTF-8 continuation bytes are skipped.
bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

}  // namespace

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
    // LF, CRLF and a lone CR (old Mac files) each end a line, as the grammar's comments end there.
    line_starts_.push_back(0);
    for (std::uint32_t i = 0; i < text_.size(); ++i)
        if (text_[i] == '\n' || (text_[i] == '\r' && (i + 1 == text_.size() || text_[i + 1] != '\n'))) line_starts_.push_back(i + 1);
    std::uint32_t chars = 0;
    for (std::uint32_t i = 0; i < text_.size(); ++i) {
        if (i % block == 0) chars_before_block_.push_back(chars);
        if (!continuation(text_[i])) ++chars;
    }
}

std::uint32_t SourceFile::chars_before(std::uint32_t offset) const {
    if (offset == 0) return 0;
    const std::uint32_t b = (offset - 1) / block;
    std::uint32_t chars = chars_before_block_[b];
    for (std::uint32_t i = b * block; i < offset; ++i)
        if (!continuation(text_[i])) ++chars;
    return chars;
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
    offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
    auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const auto line = static_cast<std::uint32_t>(it - line_starts_.begin());
    std::uint32_t from = line_starts_[line - 1];
    if (line == 1 && text_.starts_with("\xEF\xBB\xBF")) from = std::min<std::uint32_t>(3, offset);  // an invisible BOM
    return {line, 1 + chars_before(offset) - chars_before(from)};
}

std::string_view SourceFile::line_text(std::uint32_t line) const {
    if (line == 0 || line > line_starts_.size()) return {};
    const std::uint32_t begin = line_starts_[line - 1];
    std::uint32_t end = line < line_starts_.size() ? line_starts_[line] : static_cast<std::uint32_t>(text_.size());
    const std::uint32_t skip = (line == 1 && text_.starts_with("\xEF\xBB\xBF")) ? 3 : 0;
    if (end >= begin + skip) return trimmed(begin + skip, end);
    return {};
}

std::string_view SourceFile::trimmed(std::uint32_t begin, std::uint32_t end) const {
    while (end > begin && (text_[end - 1] == '\n' || text_[end - 1] == '\r')) --end;
    return std::string_view(text_).substr(begin, end - begin);
}

std::uint32_t SourceSet::add(std::string path, std::string text) {
    files_.push_back(std::make_unique<SourceFile>(std::move(path), std::move(text)));
    return static_cast<std::uint32_t>(files_.size() - 1);
}

std::string SourceSet::position(Range r) const {
    const SourceFile& f = file(r.file);
    const LineCol lc = f.line_col(r.begin);
    return f.path() + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.column);
}

}  // namespace ethos
