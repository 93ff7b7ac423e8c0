#include "grammar/code_log.hpp"

#include <cstdlib>
#include <string>

#include "grammar/write_file.hpp"

namespace ethos {

void log_emitted_code(std::string_view code) {
    const char* file = std::getenv("ETHOS_CODE_LOG");
    if (file == nullptr || *file == '\0' || code.empty()) return;
    // One write of one short line: O_APPEND keeps the lines of concurrent processes whole. A log
    // that cannot be written (a FIFO no one reads) is not the user's problem: it is left.
    const std::string line = std::string(code) + "\n";
    (void)write_file(file, line, WriteMode::append);
}

}  // namespace ethos
