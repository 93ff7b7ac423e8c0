#include "grammar/source.hpp"

#include <algorithm>

namespace ethos {

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
    // LF, CRLF and a lone CR (old Mac files) each end a line, as the grammar's comments end there.
    line_starts_.push_back(0);
    for (std::uint32_t i = 0; i < text_.size(); ++i)
        if (text_[i] == '\n' || (text_[i] == '\r' && (i + 1 == text_.size() || text_[i + 1] != '\n'))) line_starts_.push_back(i + 1);
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
    offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
    auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const auto line = static_cast<std::uint32_t>(it - line_starts_.begin());
    std::uint32_t column = 1;
    std::uint32_t from = line_starts_[line - 1];
    if (line == 1 && text_.starts_with("\xEF\xBB\xBF")) from = std::min<std::uint32_t>(3, offset);  // an invisible BOM
    for (std::uint32_t i = from; i < offset; ++i)
        if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;  // skip UTF-8 continuation bytes
    return {line, column};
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
