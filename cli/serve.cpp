// `ethos serve POLICY…`: the governor as a long-lived process for robot stacks (docs/serve.md).
// The protocol is ethos::Service's, the transports server/'s; here are the flags and the log.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <grp.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/report.hpp"
#include "ethos/service.hpp"
#include "grammar/code_log.hpp"
#include "server/decision_log.hpp"
#include "server/server.hpp"

namespace ethos::cli {

namespace {

// Every line of the log (docs/serve.md §7): `TIME ethos serve: MESSAGE`, TIME in UTC (RFC 3339,
// milliseconds). A message of several lines is several log lines, with the same time. One
// fmt::print is one write: lines from several threads do not interleave.
void log_line(std::string_view message) {
    const std::string time = log_time();
    std::string out;
    std::size_t begin = 0;
    do {
        std::size_t end = message.find('\n', begin);
        if (end == std::string_view::npos) end = message.size();
        out += fmt::format("{} ethos serve: {}\n", time, message.substr(begin, end - begin));
        begin = end + 1;
    } while (begin < message.size());
    fmt::print(stderr, "{}", out);
}

// `--socket-mode 0660`: octal digits, 0 to 0777.
std::optional<mode_t> octal_mode(const std::string& text) {
    if (text.empty() || text.size() > 4 || text.find_first_not_of("01234567") != std::string::npos) return std::nullopt;
    const unsigned long mode = std::stoul(text, nullptr, 8);
    if (mode > 0777) return std::nullopt;
    return static_cast<mode_t>(mode);
}

// `--socket-group`: a group's name, or its number.
std::optional<gid_t> group_id(const std::string& text) {
    std::vector<char> buffer(16384);
    group g{}, *found = nullptr;
    if (::getgrnam_r(text.c_str(), &g, buffer.data(), buffer.size(), &found) == 0 && found) return found->gr_gid;
    if (!text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos) {
        const auto gid = static_cast<gid_t>(std::stoul(text));
        if (::getgrgid_r(gid, &g, buffer.data(), buffer.size(), &found) == 0 && found) return gid;
    }
    return std::nullopt;
}

}  // namespace

int run_serve(const Common& common, const ServeOptions& o) {
    // Before anything slow: a SIGTERM while the policies load waits for the server, which drains.
    server::hold_signals();
    if (o.policies.size() > 1 && (!o.governor.empty() || !o.kb.empty())) {
        report_error(common, code::usage, "ethos serve", fmt::format("--{} applies to one policy; {} are given", o.governor.empty() ? "kb" : "governor", o.policies.size()));
        return bad_input;
    }
    server::Options transport;
    if (!o.socket_mode.empty()) {
        const auto mode = octal_mode(o.socket_mode);
        if (!mode) {
            report_error(common, code::socket_mode, "ethos serve", fmt::format("--socket-mode {}: expected an octal mode from 0 to 0777, such as 0660", o.socket_mode));
            return bad_input;
        }
        transport.socket_mode = *mode;
    }
    if (!o.socket_group.empty()) {
        const auto gid = group_id(o.socket_group);
        if (!gid) {
            report_error(common, code::socket_group, "ethos serve", fmt::format("--socket-group {}: there is no such group", o.socket_group));
            return bad_input;
        }
        transport.socket_group = *gid;
        transport.socket_group_name = o.socket_group;
    }
    if (o.socket.empty() && (transport.socket_mode || transport.socket_group)) {
        const bool mode = transport.socket_mode.has_value();
        report_error(common, mode ? code::socket_mode : code::socket_group, "ethos serve",
                     fmt::format("--socket-{} applies to --socket, which is not given", mode ? "mode" : "group"));
        return bad_input;
    }
    if (o.decision_log.empty() && (o.decision_log_max_bytes || o.decision_log_keep)) {
        report_error(common, code::decision_log, "ethos serve",
                     fmt::format("--decision-log-{} applies to --decision-log, which is not given", o.decision_log_max_bytes ? "max-bytes" : "keep"));
        return bad_input;
    }

    ServiceOptions options;
    for (const std::string& p : o.policies) options.policies.emplace_back(p);
    if (!o.governor.empty()) options.load.governor = o.governor;
    if (!o.kb.empty()) options.load.case_base = o.kb;
    options.load.stdlib = common.stdlib_dir;
    options.load.import_path = common.import_path;
    options.max_line_bytes = o.max_line_bytes;
    // A reload's lines, one write with one time: together in the log, whatever else is logged meanwhile.
    options.on_reload = [](const ReloadReport& report) { log_line(fmt::format("{}", fmt::join(server::reload_lines(report), "\n"))); };
    std::shared_ptr<server::DecisionLog> decisions;
    if (!o.decision_log.empty()) {
        server::DecisionLogOptions d;
        d.file = o.decision_log;
        if (o.decision_log_max_bytes) d.max_bytes = *o.decision_log_max_bytes;
        if (o.decision_log_keep) d.keep = *o.decision_log_keep;
        d.warn = [](std::string_view message) {
            log_emitted_code(code::decision_log_write);
            log_line(fmt::format("warning[{}]: {}", code::decision_log_write, message));
        };
        auto opened = server::DecisionLog::open(std::move(d));
        if (!opened) {
            report_error(common, code::decision_log, "ethos serve", opened.error().message);
            return bad_input;
        }
        decisions = std::move(opened.value());
        options.on_decision = [decisions](std::string_view line) {
            Status written = decisions->write(line);
            if (!written) {
                log_emitted_code(code::decision_log_write);
                log_line(fmt::format("error[{}]: {}; the decision is not given (-32003)", code::decision_log_write, written.error().message));
            }
            return written;
        };
    }
    Loaded<Service> service = Service::start(options);
    report(common, service);
    if (!service) return bad_input;

    if (!o.socket.empty()) transport.socket = o.socket;
    if (o.tcp_port) transport.tcp_port = static_cast<std::uint16_t>(*o.tcp_port);
    transport.threads = o.threads;
    transport.max_clients = o.max_clients;
    transport.log = log_line;
    for (const ServedPolicy& p : service.value->policies()) transport.banner.push_back(fmt::format("serving {} ({}) from {}", p.name, p.digest, p.file));
    if (decisions) transport.banner.push_back(fmt::format("logging decisions to {}", o.decision_log));
    if (Status s = server::serve(*service.value, transport); !s) {
        const std::string& m = s.error().message;
        const char* c = m.starts_with("--socket-mode") ? code::socket_mode : m.starts_with("--socket-group") ? code::socket_group : code::serve;
        report_error(common, c, "ethos serve", m);
        return bad_input;
    }
    return ok;
}

}  // namespace ethos::cli
