// A file descriptor that closes itself: what the reader and the writer of files share.
#pragma once

#include <unistd.h>

#include <utility>

namespace ethos {

class UniqueFd {
public:
    UniqueFd() = default;
    explicit UniqueFd(int fd) : fd_(fd) {}
    ~UniqueFd() { reset(); }
    UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
    UniqueFd& operator=(UniqueFd&& other) noexcept {
        if (this != &other) {
            reset();
            fd_ = std::exchange(other.fd_, -1);
        }
        return *this;
    }
    UniqueFd(const UniqueFd&) = delete;
    UniqueFd& operator=(const UniqueFd&) = delete;

    explicit operator bool() const { return fd_ >= 0; }
    int get() const { return fd_; }
    // Closes now; false when close reports an error (for a file written, data that may be lost).
    bool reset() {
        if (fd_ < 0) return true;
        const bool ok = ::close(std::exchange(fd_, -1)) == 0;
        return ok;
    }

private:
    int fd_ = -1;
};

}  // namespace ethos
