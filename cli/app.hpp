// The `ethos` command line as a function: parses `argv` (CLI11), runs the subcommand it names and
// returns the process's exit code (cli/commands.hpp: 0 ok, 1 failed, 2 bad input or usage, 3
// internal). main() (cli/main.cpp) calls it inside its catch-all; so does the fuzz target of the
// command line (fuzz/cli.cpp). Writes to stdout and stderr; `serve` blocks on its transport.
#pragma once

namespace ethos::cli {

int run_app(int argc, char** argv);

}  // namespace ethos::cli
