// The manual pages, ethos(1) and ethos-COMMAND(1) for each command, written from the command
// line's own definition (cli/app.cpp: every command, argument and flag with its help text) and a
// paragraph per command kept in cli/manual.cpp, so that they cannot drift from the CLI. The build
// writes them by running `ethos --write-man-pages DIR` (a hidden flag; cli/CMakeLists.txt), and
// `cmake --install` installs them in share/man/man1.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace ethos::cli {

// Writes DIR/ethos.1 and DIR/ethos-COMMAND.1 for each command of `app`; exit status 0, else 2
// (a folder that cannot be written, said on stderr).
int write_man_pages(const CLI::App& app, const std::string& dir);

}  // namespace ethos::cli
