// `ethos serve --decision-log FILE` (docs/serve.md §6): one JSON line per decision answered,
// appended whole by one write(2) before the answer is given (so that no answered decision is
// missing after any end of the process, SIGTERM or worse), in a file created with mode 0600 and
// rotated by size between lines: FILE, FILE.1 (the newest of the old ones) … FILE.K.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "ethos/result.hpp"

namespace ethos::server {

struct DecisionLogOptions {
    std::filesystem::path file;
    std::uint64_t max_bytes = 16u << 20;   // FILE rotates before a line would take it past this (16 MiB)
    std::size_t keep = 8;                  // rotated files kept, FILE.1 … FILE.keep; the oldest goes
    // A rotation that fails (say why): the line goes on in FILE, which then grows past max_bytes.
    std::function<void(std::string_view)> warn = [](std::string_view) {};
};

// The mode a decision log is created with (its umask may narrow it, never widen it); an existing
// file is appended to and keeps its own.
inline constexpr mode_t decision_log_mode = 0600;

class DecisionLog {
    struct Key {
        explicit Key() = default;
    };

public:
    // Opens (or creates) the file; a FIFO, a directory or what cannot be opened is refused, with a
    // message naming the flag. A character device (/dev/null) is written and never rotated.
    static Result<std::unique_ptr<DecisionLog>> open(DecisionLogOptions options);
    ~DecisionLog();
    DecisionLog(const DecisionLog&) = delete;
    DecisionLog& operator=(const DecisionLog&) = delete;

    // Appends `line` and its \n, whole, from any thread; a line longer than max_bytes has a file of
    // its own. An error leaves no part of the line in the file.
    Status write(std::string_view line);

    DecisionLog(Key, DecisionLogOptions options, int fd, bool rotates, std::uint64_t size);   // by open() only

private:
    void rotate();

    DecisionLogOptions options_;
    std::mutex mutex_;   // guards everything below: one line at a time
    int fd_;
    bool rotates_;       // a regular file; a device is not rotated
    std::uint64_t size_;
};

}  // namespace ethos::server
