// The governor as a service: JSON-RPC 2.0 requests, one per line, answered from policies kept
// loaded (docs/serve.md). No transport here: `ethos serve` carries the lines over stdio, a Unix
// socket and loopback TCP; an embedder may carry them over its own.
//
//   Service   the loaded policies and the server's counters, shared by every client. Copies share
//             one service; every member is safe to call from any thread. Reload is atomic: a
//             request holds the policies it started with until it is answered.
//   Session   one client's context (its deciders). Not for concurrent use: one per connection.
#pragma once

#include <cstdint>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ethos/ethos.hpp"

namespace ethos {

namespace detail {
struct ServiceData;
struct SessionData;
}  // namespace detail

// The error codes of the protocol: JSON-RPC's own, and the server's (−32000 to −32099).
enum class RpcError : int {
    parse_error = -32700,        // the line is not JSON
    invalid_request = -32600,    // JSON, but not a JSON-RPC 2.0 request
    method_not_found = -32601,
    invalid_params = -32602,     // the message names the JSON path, e.g. params.blackboard.hour
    internal_error = -32603,
    line_too_long = -32000,      // longer than ServiceOptions::max_line_bytes
    too_many_clients = -32001,   // the transport's limit on clients
    reload_failed = -32002,      // the old policies stay; data.problems says why
    decision_log_failed = -32003,   // the decision was made, but not logged: it is not given
};

struct ReloadReport;

struct ServiceOptions {
    std::vector<std::filesystem::path> policies;   // each served under its governor's name
    LoadOptions load;                              // for every policy, at start and at each reload
    std::size_t max_line_bytes = 1u << 20;         // one line (1 MiB) as sent, without its \n
    // Arrays and objects within one another in a line: 1 to 512 (a request is parsed and copied
    // by recursion, one level at a time); Service::start refuses any other value.
    std::size_t max_nesting = 512;
    // Called after every reload, the `reload` method's and Service::reload()'s, one reload at a
    // time, from the thread that reloaded (docs/serve.md: the server logs it).
    std::function<void(const ReloadReport&)> on_reload;
    // Called for every decision a `decide` answers, from any thread at once, with its
    // decision-log line (docs/serve.md §6; JSON without its \n), before the answer is given. An
    // error makes the answer −32003 with its message: a decision that cannot be logged is not given.
    std::function<Status(std::string_view line)> on_decision;
};

struct ServedPolicy {
    std::string name;              // the governor's: what a request's "policy" names
    std::string digest;            // Policy::digest
    std::string file;
    // From reload(): the governor's name before the reload, when the reload changed it (a request
    // that names the old one is refused from then on); empty otherwise.
    std::string renamed_from;
};

// What a reload did, for a server's log (ServiceOptions::on_reload): how it was asked for, the
// policies before and after (entry i is the same file in both), and how it ended.
struct ReloadReport {
    std::string how;                   // "method" (a client's `reload`), or what Service::reload was given
    std::string client;                // the method's: its Session's client
    std::vector<ServedPolicy> before;
    std::vector<ServedPolicy> after;   // as before when it failed: the old policies stay
    bool ok = false;
    std::vector<Problem> problems;     // why it failed (and any warnings)
    std::size_t unlisted = 0;          // problems beyond those listed
};

struct ServiceStats {
    double uptime_seconds = 0;
    std::uint64_t clients = 0;     // sessions open now
    std::uint64_t requests = 0;    // requests answered or executed (a batch counts each)
    std::uint64_t decisions = 0;
    std::uint64_t errors = 0;      // error answers
    std::uint64_t reloads = 0;
    std::uint64_t failed_reloads = 0;
};

// What a reload that renamed a governor says (its answer's "warnings", the server's log).
std::string renamed_warning(const ServedPolicy& policy);

// A time as the server's logs write it: UTC, RFC 3339 with milliseconds, "2026-12-24T18:40:00.123Z".
std::string log_time(std::chrono::system_clock::time_point t = std::chrono::system_clock::now());

class Service {
public:
    // Loads every policy; their governors' names must differ.
    static Loaded<Service> start(ServiceOptions options);

    // Loads every policy again from its file, all or none: when any fails to load, nothing
    // changes and the problems say why. Requests in flight finish on the policies they began with.
    // `how` is what on_reload is told asked for it ("SIGHUP").
    Loaded<std::vector<ServedPolicy>> reload(std::string_view how = "reload()") const;
    std::vector<ServedPolicy> policies() const;
    ServiceStats stats() const;
    const ServiceOptions& options() const;

    // An error answer with `id: null`, for what a transport refuses before any request is read.
    static std::string error_line(RpcError code, std::string_view message);

private:
    friend class Session;
    explicit Service(std::shared_ptr<detail::ServiceData> data);
    std::shared_ptr<detail::ServiceData> data_;
};

class Session {
public:
    // `client` names the client in the decision log: "stdio", "unix#3", "tcp:127.0.0.1:50312".
    explicit Session(Service service, std::string client = "api");
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    // The answer to one line, without its line break: empty for a notification, a batch of
    // notifications or a blank line. Never throws but std::bad_alloc.
    std::string answer(std::string_view line);
    // The answer to a line longer than max_line_bytes, for a transport that refuses it before
    // its end has arrived (and skips the rest of it): the same as answer() gives it whole.
    std::string too_long();

private:
    Service service_;
    std::unique_ptr<detail::SessionData> deciders_;
    std::string client_;
};

}  // namespace ethos
