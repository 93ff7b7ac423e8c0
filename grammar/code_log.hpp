// A developer's hook on every diagnostic code ethos emits: a parser's or checker's diagnostic, a
// case file's problem, the command line's own errors, a lint finding. With ETHOS_CODE_LOG=FILE in
// the environment each one is appended to FILE, one code a line; the test suite sets it, and
// tests/codes/check_codes.py proves that every code of docs/diagnostics.md is emitted by some test.
// Unset (as for every user), it costs one getenv per diagnostic and does nothing. A log that
// cannot be written is passed over: the hook never changes what ethos does or prints.
#pragma once

#include <string_view>

namespace ethos {

void log_emitted_code(std::string_view code);

}  // namespace ethos
