#include "grammar/code_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace ethos {

void log_emitted_code(std::string_view code) {
    const char* file = std::getenv("ETHOS_CODE_LOG");
    if (file == nullptr || *file == '\0' || code.empty()) return;
    const int fd = ::open(file, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return;
    // One write of one short line: O_APPEND keeps the lines of concurrent processes whole.
    const std::string line = std::string(code) + "\n";
    [[maybe_unused]] const ssize_t written = ::write(fd, line.data(), line.size());
    ::close(fd);
}

}  // namespace ethos
