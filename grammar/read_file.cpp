#include "grammar/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <fmt/format.h>

#include "grammar/unique_fd.hpp"

namespace ethos {

namespace {

std::string limit_text(std::size_t max_bytes) {
    return max_bytes % (1u << 20) == 0 ? fmt::format("{} bytes ({} MiB)", max_bytes, max_bytes >> 20) : fmt::format("{} bytes", max_bytes);
}

// Reads in chunks and stops past the limit: a stream's size is not known before.
Result<std::string> read_bounded(int fd, std::size_t max_bytes) {
    std::string text;
    char chunk[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return Error{"it cannot be read"};
        if (n == 0) return text;
        text.append(chunk, static_cast<std::size_t>(n));
        if (text.size() > max_bytes) return Error{fmt::format("it is longer than the limit of {}", limit_text(max_bytes))};
    }
}

}  // namespace

Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes, Streams streams) {
    // What the file is, is asked of the file opened, not of its name: a name that is a regular file
    // when looked at and a FIFO when opened (replaced in between) must not block. Opening a FIFO
    // without O_NONBLOCK waits for its writer, which only a stream named by the user may do (as
    // `cat` does).
    const int flags = O_RDONLY | O_CLOEXEC | O_NOCTTY | (streams == Streams::refused ? O_NONBLOCK : 0);
    UniqueFd fd;
    for (;;) {
        fd = UniqueFd(::open(path.c_str(), flags));
        if (fd || errno != EINTR) break;
    }
    if (!fd) return Error{errno == ENOENT || errno == ENOTDIR ? "no such file" : "it cannot be opened for reading"};
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) return Error{"it cannot be read"};
    if (S_ISDIR(st.st_mode)) return Error{"it is a directory, not a file"};
    if (streams == Streams::refused && !S_ISREG(st.st_mode)) return Error{"it is not a regular file"};
    if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes)
        return Error{fmt::format("it is {} bytes; the limit is {}", st.st_size, limit_text(max_bytes))};
    return read_bounded(fd.get(), max_bytes);
}

Result<std::string> read_stdin(std::size_t max_bytes) { return read_bounded(STDIN_FILENO, max_bytes); }

}  // namespace ethos
