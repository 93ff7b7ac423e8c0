// Reading a file that ethos was given, written once for every reader (policies and their imports,
// case bases, blackboards, ethos.toml, golden files): never a directory, never a device or a pipe
// that could block or never end (unless the caller was named the stream itself, `check
// /dev/stdin`), never more than a limit. A failure says why in words a person can act on.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "ethos/result.hpp"

namespace ethos {

enum class Streams { refused, allowed };

// The text of `path`, of at most `max_bytes`; or an Error whose message is the reason alone ("no
// such file", "it is not a regular file", "it is 5000000 bytes; the limit is 4194304 bytes
// (4 MiB)"), for the caller to place ("cannot read the case base: …").
Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes, Streams streams = Streams::refused);

// Standard input, up to `max_bytes` (`ethos decide --input -`).
Result<std::string> read_stdin(std::size_t max_bytes);

}  // namespace ethos
