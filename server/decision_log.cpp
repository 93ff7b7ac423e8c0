#include "server/decision_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>

namespace ethos::server {

namespace {

int open_file(const std::filesystem::path& file) {
    // O_NONBLOCK: a FIFO without a reader is refused at once (ENXIO), never waited on.
    return ::open(file.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, decision_log_mode);
}

}  // namespace

Result<std::unique_ptr<DecisionLog>> DecisionLog::open(DecisionLogOptions options) {
    const std::string name = options.file.string();
    const int fd = open_file(options.file);
    if (fd < 0) {
        const int e = errno;
        if (e == ENXIO) return Error{fmt::format("--decision-log {}: it is a FIFO that no process reads; the decision log must be a file", name)};
        return Error{fmt::format("--decision-log {}: cannot open it for appending: {}", name, std::strerror(e))};
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !(S_ISREG(st.st_mode) || S_ISCHR(st.st_mode))) {
        ::close(fd);
        return Error{fmt::format("--decision-log {}: it is not a regular file; the decision log must be a file", name)};
    }
    // Writes block from now on: a full disk is an error, a slow one is waited for.
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return std::make_unique<DecisionLog>(Key{}, std::move(options), fd, S_ISREG(st.st_mode), static_cast<std::uint64_t>(st.st_size));
}

DecisionLog::DecisionLog(Key, DecisionLogOptions options, int fd, bool rotates, std::uint64_t size)
    : options_(std::move(options)), fd_(fd), rotates_(rotates), size_(size) {}

DecisionLog::~DecisionLog() {
    if (fd_ >= 0) ::close(fd_);
}

// FILE.(K-1) becomes FILE.K (the oldest, FILE.K, goes), …, FILE becomes FILE.1; a new FILE is
// created. Between lines, under the lock: no line is split across files.
void DecisionLog::rotate() {
    namespace fs = std::filesystem;
    const std::string base = options_.file.string();
    auto numbered = [&](std::size_t k) { return fmt::format("{}.{}", base, k); };
    for (std::size_t k = options_.keep; k >= 2; --k)
        if (std::rename(numbered(k - 1).c_str(), numbered(k).c_str()) != 0 && errno != ENOENT)
            options_.warn(fmt::format("--decision-log {}: cannot rename {} to {}: {}", base, numbered(k - 1), numbered(k), std::strerror(errno)));
    if (std::rename(base.c_str(), numbered(1).c_str()) != 0) {
        options_.warn(fmt::format("--decision-log {}: cannot rotate it to {}: {}; it grows past --decision-log-max-bytes", base, numbered(1),
                                  std::strerror(errno)));
        return;
    }
    const int fd = open_file(options_.file);
    if (fd < 0) {   // the lines go on in the file now called FILE.1, still open: none is lost
        options_.warn(fmt::format("--decision-log {}: cannot create it again after rotating it to {}: {}; the lines go on in {}", base,
                                  numbered(1), std::strerror(errno), numbered(1)));
        return;
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    ::close(fd_);
    fd_ = fd;
    size_ = 0;
}

Status DecisionLog::write(std::string_view line) {
    std::string text;
    text.reserve(line.size() + 1);
    text.append(line);
    text += '\n';
    std::lock_guard lock(mutex_);
    if (rotates_ && size_ > 0 && size_ + text.size() > options_.max_bytes) rotate();
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int e = n < 0 ? errno : ENOSPC;
            // What was written of the line goes again: a line is in the log whole or not at all.
            if (done > 0 && rotates_) {
                [[maybe_unused]] const int undone = ::ftruncate(fd_, static_cast<off_t>(size_));
            }
            return Error{fmt::format("--decision-log {}: cannot write: {}", options_.file.string(), std::strerror(e))};
        }
        done += static_cast<std::size_t>(n);
    }
    size_ += text.size();
    return {};
}

}  // namespace ethos::server
