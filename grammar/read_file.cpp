#include "grammar/read_file.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <system_error>

namespace ethos {

namespace {

std::string limit_text(std::size_t max_bytes) {
    return max_bytes % (1u << 20) == 0 ? fmt::format("{} bytes ({} MiB)", max_bytes, max_bytes >> 20) : fmt::format("{} bytes", max_bytes);
}

// Reads in chunks and stops past the limit: a stream's size is not known before.
Result<std::string> read_bounded(std::istream& in, std::size_t max_bytes) {
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > max_bytes) return Error{fmt::format("it is longer than the limit of {}", limit_text(max_bytes))};
    }
    if (in.bad()) return Error{"it cannot be read"};
    return text;
}

}  // namespace

Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes, Streams streams) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec)) return Error{"it is a directory, not a file"};
    if (!fs::exists(path, ec)) return Error{"no such file"};
    if (streams == Streams::refused && !fs::is_regular_file(path, ec)) return Error{"it is not a regular file"};
    const auto size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) return Error{fmt::format("it is {} bytes; the limit is {}", size, limit_text(max_bytes))};
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{"it cannot be opened for reading"};
    return read_bounded(in, max_bytes);
}

Result<std::string> read_stdin(std::size_t max_bytes) { return read_bounded(std::cin, max_bytes); }

}  // namespace ethos
