// `ethos serve POLICY…`: the governor as a long-lived process for robot stacks (docs/serve.md).
// The protocol is ethos::Service's, the transports server/'s; here are the flags and the log.
#include <fmt/format.h>

#include <cstdio>

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "ethos/service.hpp"
#include "server/server.hpp"

namespace ethos::cli {

int run_serve(const Common& common, const ServeOptions& o) {
    // Before anything slow: a SIGTERM while the policies load waits for the server, which drains.
    server::hold_signals();
    if (o.policies.size() > 1 && (!o.governor.empty() || !o.kb.empty())) {
        report_error(common, code::usage, "ethos serve", fmt::format("--{} applies to one policy; {} are given", o.governor.empty() ? "kb" : "governor", o.policies.size()));
        return bad_input;
    }
    ServiceOptions options;
    for (const std::string& p : o.policies) options.policies.emplace_back(p);
    if (!o.governor.empty()) options.load.governor = o.governor;
    if (!o.kb.empty()) options.load.case_base = o.kb;
    options.load.stdlib = common.stdlib_dir;
    options.load.import_path = common.import_path;
    options.max_line_bytes = o.max_line_bytes;
    Loaded<Service> service = Service::start(options);
    report(common, service);
    if (!service) return bad_input;

    server::Options transport;
    if (!o.socket.empty()) transport.socket = o.socket;
    if (o.tcp_port) transport.tcp_port = static_cast<std::uint16_t>(*o.tcp_port);
    transport.threads = o.threads;
    transport.max_clients = o.max_clients;
    // One fmt::print is one write: lines from several threads do not interleave.
    transport.log = [](std::string_view line) { fmt::print(stderr, "ethos serve: {}\n", line); };
    for (const ServedPolicy& p : service.value->policies()) transport.log(fmt::format("serving {} ({}) from {}", p.name, p.digest, p.file));
    if (Status s = server::serve(*service.value, transport); !s) {
        report_error(common, code::serve, "ethos serve", s.error().message);
        return bad_input;
    }
    return ok;
}

}  // namespace ethos::cli
