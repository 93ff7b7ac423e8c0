// Writing a file that ethos was told to write, written once for every writer (`fmt --write`,
// `--csv`, `--svg`, `--junit`, `test --update`'s goldens, `init`'s project, the code log): never a
// directory, and never a FIFO that no process reads, whose opening would wait for ever. A pipe
// that has its reader (`--csv /dev/stdout` in a pipeline), a terminal or /dev/null is written as
// the user asked. A failure says why in words a person can act on.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "ethos/result.hpp"
#include "grammar/unique_fd.hpp"

namespace ethos {

enum class WriteMode { replace, append };

// A file open for writing, written through to the end or to the first failure.
class OutputFile {
public:
    // Creates or empties `path` (or appends to it); or an Error whose message is the reason alone
    // ("it is a directory, not a file", "it is a FIFO that no process reads (writing to it would
    // wait for ever)"), for the caller to place ("--csv x.csv: cannot write the file: …").
    static Result<OutputFile> open(const std::filesystem::path& path, WriteMode mode = WriteMode::replace);

    // All of `text`, or why not.
    Status write(std::string_view text);
    // Closes the file; the first failure of a write or of closing it.
    Status close();

private:
    explicit OutputFile(UniqueFd fd) : fd_(std::move(fd)) {}
    UniqueFd fd_;
    // Why the first write that failed did; empty while none has. (Not an optional: g++ 12 at -O3
    // warns falsely that a moved std::optional<std::string> may be used uninitialized.)
    std::string failure_;
};

// `text` as the whole of `path` (or appended to it), through OutputFile.
Status write_file(const std::filesystem::path& path, std::string_view text, WriteMode mode = WriteMode::replace);

}  // namespace ethos
