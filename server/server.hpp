// The transports of `ethos serve` (docs/serve.md): JSON lines over stdin/stdout, or over a Unix
// socket and a loopback TCP port for concurrent clients, each client with its own ethos::Session.
// Built on Boost.Asio and the public API only; the protocol itself is ethos::Service's.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ethos/result.hpp"
#include "ethos/service.hpp"

namespace ethos::server {

struct Options {
    std::optional<std::filesystem::path> socket;   // a Unix-domain socket to create
    // The socket file's mode (without it: 0777 less the umask) and group (without it: the
    // process's), set as it is created: it never exists with more permissions than these.
    std::optional<mode_t> socket_mode;
    std::optional<gid_t> socket_group;
    std::string socket_group_name;                 // for the messages: as --socket-group gave it
    std::optional<std::uint16_t> tcp_port;         // on 127.0.0.1; 0 picks a free port
    // Clients connected at once; one more is answered with too_many_clients and closed.
    std::size_t max_clients = 64;
    std::size_t threads = 0;                       // 0: one per core
    // One line to stderr per event (listening, draining): who is served and how. The reloads are
    // the Service's to tell (ServiceOptions::on_reload, reload_lines).
    std::function<void(std::string_view)> log = [](std::string_view) {};
    // Logged once the listeners are open, before `listening on …` and `ready` (what is served):
    // a start that fails prints only why.
    std::vector<std::string> banner;
};

// With neither a socket nor a port, serves stdin and stdout until stdin ends. Otherwise serves
// the listeners until SIGTERM or SIGINT. Either way SIGHUP reloads the policies, and the end is a
// drain: no new connection or request is taken, every request already received is answered,
// then serve returns ok. It fails only when a listener cannot be opened.
Status serve(const Service& service, const Options& options);

// What the log says of a reload (docs/serve.md §7): a line per policy, `reload by SIGHUP: ok:
// NAME OLD -> NEW (FILE)` or `reload by method from unix#2: failed: NAME OLD stays (FILE)`, then
// the warnings, and the problems of a failed one, each line of them indented by two spaces.
std::vector<std::string> reload_lines(const ReloadReport& report);

// Blocks SIGTERM, SIGINT and SIGHUP in the calling thread, and so in the threads it starts from
// then on. Called first thing, before the policies load (which may take seconds), it makes a signal
// sent before the server is ready wait for serve() instead of ending the process by its default
// action: serve() takes them once its handlers are in place. serve() leaves them blocked when it
// returns, so that a second SIGTERM during the drain cannot end the process on its way out.
void hold_signals();

}  // namespace ethos::server
