#include "grammar/write_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

namespace ethos {

namespace {

// Why `path` could not be opened for writing, from the errno of open().
std::string open_failure(const std::filesystem::path& path, int error) {
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    switch (error) {
    case EISDIR: return "it is a directory, not a file";
    case ENXIO:
        // open(O_WRONLY | O_NONBLOCK) of a FIFO with no reader; of a socket always.
        if (exists && S_ISFIFO(st.st_mode)) return "it is a FIFO that no process reads (writing to it would wait for ever)";
        if (exists && S_ISSOCK(st.st_mode)) return "it is a socket, not a file";
        return "no device answers at it";
    case ENOENT: return "its folder does not exist";
    case ENOTDIR: return "a part of its path is not a folder";
    case EACCES:
    case EPERM: return "permission denied";
    case EROFS: return "it is on a read-only file system";
    default: return fmt::format("it cannot be opened for writing ({})", std::strerror(error));
    }
}

}  // namespace

Result<OutputFile> OutputFile::open(const std::filesystem::path& path, WriteMode mode) {
    // O_NONBLOCK: opening a FIFO that no process reads fails (ENXIO) instead of waiting for a
    // reader that may never come. Once open, writes block as usual, so that a pipe with a slow
    // reader is written whole.
    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK | (mode == WriteMode::append ? O_APPEND : O_TRUNC);
    UniqueFd fd;
    for (;;) {
        fd = UniqueFd(::open(path.c_str(), flags, 0666));
        if (fd || errno != EINTR) break;
    }
    if (!fd) return Error{open_failure(path, errno)};
    struct stat st {};
    if (::fstat(fd.get(), &st) == 0 && S_ISDIR(st.st_mode)) return Error{"it is a directory, not a file"};
    const int now = ::fcntl(fd.get(), F_GETFL);
    if (now < 0 || ::fcntl(fd.get(), F_SETFL, now & ~O_NONBLOCK) < 0) return Error{fmt::format("it cannot be written ({})", std::strerror(errno))};
    return OutputFile(std::move(fd));
}

Status OutputFile::write(std::string_view text) {
    if (!failure_.empty()) return Error{failure_};
    if (!fd_) return Error{"it is closed"};
    while (!text.empty()) {
        const ssize_t n = ::write(fd_.get(), text.data(), text.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            failure_ = n < 0 && errno == ENOSPC ? "the disk is full" : n < 0 && errno == EPIPE ? "its reader has gone" : "it cannot be written";
            return Error{failure_};
        }
        text.remove_prefix(static_cast<std::size_t>(n));
    }
    return {};
}

Status OutputFile::close() {
    const bool open = static_cast<bool>(fd_);
    const bool closed = fd_.reset();
    if (!failure_.empty()) return Error{failure_};
    if (!open) return Error{"it is closed"};
    if (!closed) return Error{"it cannot be written"};
    return {};
}

Status write_file(const std::filesystem::path& path, std::string_view text, WriteMode mode) {
    auto file = OutputFile::open(path, mode);
    if (!file) return Status(file.error());
    if (Status s = file->write(text); !s) return s;
    return file->close();
}

}  // namespace ethos
