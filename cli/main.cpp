// The `ethos` command line: main() and its last line of defence. The parsing and the dispatch to
// the subcommands are run_app (cli/app.cpp). Exit codes: 0 ok, 1 a check or test failed, 2 bad
// input or usage, 3 internal error.
#include <exception>
#include <fmt/format.h>

#include "cli/app.hpp"
#include "cli/commands.hpp"

int main(int argc, char** argv) {
    try {
        return ethos::cli::run_app(argc, argv);
    } catch (const std::exception& e) {
        fmt::print(stderr, "ethos: internal error: {}\n", e.what());
        return ethos::cli::internal;
    }
}
